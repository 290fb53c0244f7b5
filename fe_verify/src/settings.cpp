#include "settings.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cermet/fe/fe_run.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/keyed_input.hpp"
#include "cermet/mixture/phase_map_io.hpp"

namespace cermet::fe {

void declare_fe_parameters(io::ParameterSchema& s) {
  scene::declare_specimen_parameters(s);
  scene::declare_bending_parameters(s);
  scene::declare_load_contact_parameters(s);
  scene::declare_interface_metric_parameters(s);
  mixture::declare_material_law_parameters(s);
  s.boolean("effects.plasticity", true,
            "J2 plasticity of the binder and graded zones (false: every phase linear elastic)");

  s.choice("fe.problem", "bending", {"bending", "rve"},
           "bending: three-point bending (problem B); rve: periodic window under a macro strain "
           "(problem A)");
  s.path("fe.phase_map", "", "Phase map (HDF5); absent: a homogeneous map", true);
  s.path("fe.compare_phase_map", "",
         "RVE only: a second map (e.g. wide interfaces) whose hardening slope is compared", true);
  s.choice("fe.homogeneous_phase", "binder", {"binder", "ceramic"},
           "Phase of the homogeneous map used when no phase map is given");
  // At least 1 nm: the interface-gradient stencil spans its derivative length in pixels, and a
  // 1e-12 um pixel made it a vector of more than max_size() elements (an internal error).
  s.real("fe.homogeneous_pixel_um", 1.0, 0.001, 1e3, "um",
         "Pixel size of the homogeneous map (must divide the specimen size)");
  s.integer("fe.refinement", 0, -4, 4,
            "Cell edge = pixel * 2^(-refinement): 0 one cell per pixel, 1 four, -1 a cell per "
            "2x2 pixels");
  s.integer("fe.degree", 2, 1, 3, "Polynomial degree of the displacement (2: Q2, recommended)");
  s.choice("fe.dilatation", "auto", {"auto", "bbar", "standard"},
           "bbar: dilatation projected onto P(k-1) per cell (Q2/P1, no volumetric locking); auto: "
           "bbar in plane strain, standard in plane stress (no incompressibility constraint)");
  s.integer("fe.load_steps", 20, 1, 100000, "Equal load increments to the final load");
  s.integer("fe.newton_max_iterations", 40, 1, 500,
            "Newton iterations per load increment (establishing the first contact takes ~10)");
  s.real("fe.newton_tolerance", 1e-10, 0.0, 1e-2, "",
         "Converged when |residual| <= tolerance * |force scale| (and the macro equations)", true);
  s.integer("fe.max_cutbacks", 8, 0, 40,
            "Halvings of a load increment that fails to converge before the run stops (exit 3)");
  s.real("fe.first_increment", 0.5, 1e-3, 1.0, "",
         "First load increment as a fraction of the nominal one (plasticity starts in it); "
         "increments double after each converged one, up to the nominal");
  s.choice("fe.linear_solver", "auto", {"auto", "cg_amg", "direct"},
           "cg_amg: CG with Trilinos AMG (parallel, large meshes); direct: Amesos MUMPS (small); "
           "auto: direct up to 100k DoFs on one rank, else cg_amg");
  s.real("fe.linear_tolerance", 1e-12, 1e-16, 1e-2, "",
         "Floor of the relative CG tolerance (the forcing term follows the Newton residual)");
  s.choice("fe.forcing", "eisenstat_walker", {"eisenstat_walker", "fixed"},
           "Relative tolerance of each Newton correction: eisenstat_walker (choice 2, eta <= "
           "fe.forcing_max, never below what the Newton tolerance needs) or fixed (eta = "
           "fe.forcing_max every iteration)");
  s.real("fe.forcing_max", 0.01, 1e-12, 0.9, "",
         "eta_max of the Eisenstat-Walker forcing term, or the fixed eta");
  s.real("fe.amg_rebuild_factor", 1.5, 1.0, 1e6, "",
         "The AMG hierarchy is reused until a solve needs this factor times the iterations per "
         "decade of the solve right after the last rebuild (1: rebuild at every solve)");
  s.integer("fe.amg_smoother_sweeps", 2, 1, 20, "Chebyshev smoother sweeps per AMG level");
  s.real("fe.amg_aggregation_threshold", 1e-4, 0.0, 1.0, "",
         "AMG aggregation drops couplings weaker than this fraction of the diagonal");
  s.boolean("fe.amg_rotation_mode", true,
            "AMG near-null space with the in-plane rigid rotation besides the two translations");
  s.real("fe.contact_penalty", 10.0, 0.0, 1e8, "",
         "Penalty stiffness of the cylinder contacts in units of E_binder / h_cell (used when "
         "bending.load_contact is not patch)",
         true);
  s.path("fe.sample_points", "",
         "CSV of points (header with x_um, y_um; e.g. the MCA automaton centres) where sigma_int "
         "is sampled",
         true);
  s.real("fe.grid_spacing_um", 0.0, 0.0, 1e4, "um",
         "Spacing of the regular sampling grid (0: the pixel centres)");
  s.real_list("fe.probe_points_um", "", -1e6, 1e6, "um",
              "x1, y1, x2, y2, ...: points whose stress and displacement go into summary.json");
  s.optional();
  s.boolean("fe.output_fields", true, "Write VTU + PVD and HDF5 + XDMF fields");
  s.integer("fe.output_every", 0, 0, 100000,
            "Write fields every n-th load step (0: only the final state)");

  s.real_list("rve.window_um", "", -1e6, 1e6, "um",
              "x0, y0, width, height of the RVE window in the map (absent: the whole map)");
  s.optional();
  s.real("rve.max_strain", 0.01, 0.0, 0.2, "",
         "Final macro strain E_xx of the uniaxial (sigma_yy = sigma_xy = 0) stress-strain curve",
         true);
  s.real("rve.slope_fit_start", 0.5, 0.0, 1.0, "",
         "The hardening slope is the least-squares slope of the curve from this fraction of the "
         "final strain on",
         false, true);
  s.boolean("rve.elastic_stiffness", true, "Compute the effective elastic stiffness tensor");
}

namespace {

template <std::size_t N>
std::array<double, N> fixed_list(const io::Parameters& p, const std::string& key, double scale) {
  const auto v = p.real_list(key);
  if (v.size() != N)
    p.fail(key, "expected " + std::to_string(N) + " values", std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = v[i] * scale;
  return out;
}

}  // namespace

Settings read_settings(const io::Parameters& p) {
  Settings s;
  s.origin = p.scene_file().string();
  s.problem = p.text("fe.problem") == "rve" ? Problem::Rve : Problem::Bending;
  s.specimen = scene::read_specimen(p);
  s.fixture = scene::read_bending(p, s.specimen);
  s.plasticity = p.boolean("effects.plasticity");
  s.degree = static_cast<int>(p.integer("fe.degree"));
  s.refinement = static_cast<int>(p.integer("fe.refinement"));
  const std::string dil = p.text("fe.dilatation");
  s.bbar = dil == "bbar" || (dil == "auto" && s.specimen.plane == scene::PlaneModel::PlaneStrain);
  if (dil == "bbar" && s.specimen.plane == scene::PlaneModel::PlaneStress)
    p.fail("fe.dilatation",
           "B-bar applies to plane strain only (plane stress has no "
           "incompressibility constraint)",
           "auto or standard in plane stress");
  s.newton.max_iterations = static_cast<int>(p.integer("fe.newton_max_iterations"));
  s.newton.tolerance = p.real("fe.newton_tolerance");
  s.newton.max_cutbacks = static_cast<int>(p.integer("fe.max_cutbacks"));
  s.newton.first_increment = p.real("fe.first_increment");
  const std::string ls = p.text("fe.linear_solver");
  s.linear.solver = ls == "direct"   ? LinearSolver::Direct
                    : ls == "cg_amg" ? LinearSolver::CgAmg
                                     : LinearSolver::Auto;
  s.linear.tolerance_floor = p.real("fe.linear_tolerance");
  s.linear.forcing = p.text("fe.forcing") == "fixed" ? Forcing::Fixed : Forcing::EisenstatWalker;
  s.linear.forcing_max = p.real("fe.forcing_max");
  s.linear.amg_rebuild_factor = p.real("fe.amg_rebuild_factor");
  s.linear.amg_rotation_mode = p.boolean("fe.amg_rotation_mode");
  s.linear.amg_smoother_sweeps = static_cast<int>(p.integer("fe.amg_smoother_sweeps"));
  s.linear.amg_aggregation_threshold = p.real("fe.amg_aggregation_threshold");
  s.load_steps = static_cast<int>(p.integer("fe.load_steps"));
  s.contact_penalty = p.real("fe.contact_penalty");
  s.load_patch = p.text("bending.load_contact") == "patch";
  s.patch_half_width_m = p.real("bending.patch_half_width_um") * 1e-6;
  s.patch_stiffness_Pa = p.real("bending.patch_stiffness_GPa") * 1e9;
  if (p.has("fe.phase_map")) s.phase_map = p.path("fe.phase_map");
  if (p.has("fe.compare_phase_map")) s.compare_phase_map = p.path("fe.compare_phase_map");
  s.homogeneous_phase =
      p.text("fe.homogeneous_phase") == "ceramic" ? mixture::Phase::TiC : mixture::Phase::Binder;
  s.homogeneous_pixel_m = p.real("fe.homogeneous_pixel_um") * 1e-6;
  if (p.has("rve.window_um")) {
    s.rve_window_m = fixed_list<4>(p, "rve.window_um", 1e-6);
    if (!((*s.rve_window_m)[2] > 0 && (*s.rve_window_m)[3] > 0))
      p.fail("rve.window_um", "the window width and height must be positive",
             "x0, y0, w > 0, h > 0");
  }
  s.rve_max_strain = p.real("rve.max_strain");
  s.rve_slope_fit_start = p.real("rve.slope_fit_start");
  s.rve_elastic_stiffness = p.boolean("rve.elastic_stiffness");
  if (p.has("fe.sample_points")) s.sample_points = p.path("fe.sample_points");
  s.grid_spacing_m = p.real("fe.grid_spacing_um") * 1e-6;
  if (p.has("fe.probe_points_um")) {
    const auto v = p.real_list("fe.probe_points_um");
    if (v.size() % 2 != 0)
      p.fail("fe.probe_points_um", "an odd number of coordinates", "pairs x, y in um");
    for (std::size_t i = 0; i < v.size(); i += 2)
      s.probe_points_m.push_back({v[i] * 1e-6, v[i + 1] * 1e-6});
  }
  s.interface_metric = scene::read_interface_metric(p);
  if (s.problem == Problem::Bending)
    s.metric_region = scene::bending_metric_region(s.specimen, s.fixture, s.interface_metric);
  s.output_fields = p.boolean("fe.output_fields");
  s.output_every = static_cast<int>(p.integer("fe.output_every"));
  return s;
}

nlohmann::json to_json(const Settings& s) {
  nlohmann::json j;
  j["problem"] = s.problem == Problem::Rve ? "rve" : "bending";
  j["plane"] = scene::to_string(s.specimen.plane);
  j["plasticity"] = s.plasticity;
  j["degree"] = s.degree;
  j["refinement"] = s.refinement;
  j["dilatation"] = s.bbar ? "bbar" : "standard";
  j["load_steps"] = s.load_steps;
  j["newton_tolerance"] = s.newton.tolerance;
  j["first_increment"] = s.newton.first_increment;
  j["linear_solver"] = s.linear.solver == LinearSolver::Direct  ? "direct"
                       : s.linear.solver == LinearSolver::CgAmg ? "cg_amg"
                                                                : "auto";
  j["load_contact"] = s.load_patch ? "patch" : "cylinder_penalty";
  j["forcing"] = s.linear.forcing == Forcing::Fixed ? "fixed" : "eisenstat_walker";
  j["forcing_max"] = s.linear.forcing_max;
  j["amg_rebuild_factor"] = s.linear.amg_rebuild_factor;
  j["amg_rotation_mode"] = s.linear.amg_rotation_mode;
  return j;
}

mixture::PhaseMap load_phase_map(const Settings& s,
                                 const std::optional<std::filesystem::path>& file,
                                 const io::Parameters& params, const std::string& key) {
  using mixture::PhaseMap;
  if (file) {
    PhaseMap map =
        io::read_for_key(params, key, [&] { return mixture::read_phase_map_hdf5(*file); });
    map.validate(file->string());
    if (s.problem == Problem::Bending) {
      const double tol = 0.5 * map.pixel_size_m;
      if (std::abs(map.width_m() - s.specimen.width_m) > tol ||
          std::abs(map.height_m() - s.specimen.height_m) > tol) {
        std::ostringstream os;
        os << "the map is " << map.width_m() * 1e6 << " x " << map.height_m() * 1e6
           << " um but the specimen is " << s.specimen.width_m * 1e6 << " x "
           << s.specimen.height_m * 1e6 << " um";
        params.fail(key, os.str(), "a map of the specimen's size (specimen.width_um, height_um)");
      }
    }
    return map;
  }
  const double h = s.homogeneous_pixel_m;
  int nx = 16, ny = 16;
  if (s.problem == Problem::Bending) {
    nx = static_cast<int>(std::lround(s.specimen.width_m / h));
    ny = static_cast<int>(std::lround(s.specimen.height_m / h));
    if (nx < 1 || ny < 1 || std::abs(nx * h - s.specimen.width_m) > 1e-6 * h ||
        std::abs(ny * h - s.specimen.height_m) > 1e-6 * h)
      params.fail("fe.homogeneous_pixel_um", "does not divide the specimen size",
                  "a divisor of specimen.width_um and specimen.height_um");
  }
  PhaseMap map(nx, ny, h);
  if (s.homogeneous_phase != mixture::Phase::Binder) {
    std::fill(map.phase.begin(), map.phase.end(), static_cast<std::uint8_t>(s.homogeneous_phase));
    std::fill(map.tic_fraction.begin(), map.tic_fraction.end(), 1.0f);
  }
  map.generator = {{"kind", "homogeneous"}, {"phase", mixture::to_string(s.homogeneous_phase)}};
  return map;
}

MaterialField::MaterialField(const mixture::PhaseMap& map, const mixture::MaterialLaw& law,
                             bool plasticity)
    : map_(map), law_(law), plasticity_(plasticity) {}

double MaterialField::interpolated_c(double x, double y) const {
  const double h = map_.pixel_size_m;
  const double fx = std::clamp(x / h - 0.5, 0.0, map_.nx - 1.0);
  const double fy = std::clamp(y / h - 0.5, 0.0, map_.ny - 1.0);
  const int ix = std::min(static_cast<int>(fx), map_.nx - 2 < 0 ? 0 : map_.nx - 2);
  const int iy = std::min(static_cast<int>(fy), map_.ny - 2 < 0 ? 0 : map_.ny - 2);
  const int jx = std::min(ix + 1, map_.nx - 1), jy = std::min(iy + 1, map_.ny - 1);
  const double tx = fx - ix, ty = fy - iy;
  const auto c = [&](int i, int j) {
    return static_cast<double>(map_.tic_fraction[map_.index(i, j)]);
  };
  const double v = (1 - tx) * (1 - ty) * c(ix, iy) + tx * (1 - ty) * c(jx, iy) +
                   (1 - tx) * ty * c(ix, jy) + tx * ty * c(jx, jy);
  return std::clamp(v, 0.0, 1.0);
}

MaterialField::Point MaterialField::at(double x, double y) const {
  const std::size_t k = map_.index_at_point(x, y);
  Point out;
  out.phase = static_cast<mixture::Phase>(map_.phase[k]);
  out.tic_fraction = map_.tic_fraction[k];
  if (out.phase == mixture::Phase::Void) {
    mixture::Material ersatz = law_.binder;
    ersatz.youngs_modulus_Pa *= 1e-6;
    out.material = point_material(ersatz, false);
    return out;
  }
  double c = map_.tic_fraction[k];
  if (out.phase == mixture::Phase::Transition) {
    c = interpolated_c(x, y);
    out.tic_fraction = static_cast<float>(c);
  }
  const auto m = law_.at(out.phase, c, map_.nano_fraction[k]);
  out.material = point_material(*m, plasticity_);
  return out;
}

}  // namespace cermet::fe
