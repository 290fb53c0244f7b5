#include "compare/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mixture/phase_map_io.hpp"
#include "compare/curves.hpp"
#include "compare/plastic_zone.hpp"
#include "compare/table.hpp"

namespace cermet::compare {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw io::InputError(io::input_message(file.string(), "json", "cannot read the file",
                                           "the summary.json of a complete run"));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError(io::input_message(file.string(), "json", e.what(), "valid JSON"));
  }
}

nlohmann::json make_check(const std::string& name, double value, const std::string& relation,
                          double tolerance, const std::string& why) {
  const bool ok =
      std::isfinite(value) && (relation == "<=" ? value <= tolerance : value >= tolerance);
  return {{"name", name},           {"value", value}, {"relation", relation},
          {"tolerance", tolerance}, {"passed", ok},   {"why", why}};
}

namespace {

/// JSON number or null (NaN and infinities are not JSON).
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// A JSON value at a pointer, or null.
nlohmann::json at(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p) : nlohmann::json(nullptr);
}

double ratio(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_number() || !b.is_number() || b.get<double>() == 0) return NAN;
  return a.get<double>() / b.get<double>();
}

PointField column_field(const Table& t, const char* x, const char* y, const char* value) {
  PointField f;
  f.x_m = t.column(x);
  f.y_m = t.column(y);
  f.value = t.column(value);
  for (auto& v : f.x_m) v *= 1e-6;
  for (auto& v : f.y_m) v *= 1e-6;
  return f;
}

/// FE samples whose point was not found in the mesh carry no value.
void drop_not_found(PointField& f, const Table& t) {
  const auto& found = t.column("found");
  for (std::size_t k = 0; k < f.size(); ++k)
    if (found[k] == 0) f.value[k] = NAN;
}

/// The smoothed fields of both solvers on the comparison grid (plastic: empty when a solver
/// reports no plastic strain).
struct SmoothedFields {
  std::vector<double> mca_sigma_int_MPa, fe_sigma_int_MPa;
  std::vector<double> mca_eq_plastic_strain, fe_eq_plastic_strain;
};

void write_fields_csv(const fs::path& file, const Grid& g, const SmoothedFields& f,
                      const std::vector<std::uint8_t>& mask) {
  std::ofstream out(file);
  const bool plastic = !f.mca_eq_plastic_strain.empty() && !f.fe_eq_plastic_strain.empty();
  out << "# sigma_int" << (plastic ? " and eq_plastic_strain" : "")
      << " smoothed onto the comparison grid: nx = " << g.nx << ", ny = " << g.ny
      << ", spacing_um = " << g.spacing_m * 1e6 << " (x fastest, row 0 at the bottom)\n";
  out << "i,j,x_um,y_um,mca_MPa,fe_MPa,difference_MPa,compared"
      << (plastic ? ",mca_eq_plastic_strain,fe_eq_plastic_strain" : "") << "\n";
  char buf[260];
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      const double a = f.mca_sigma_int_MPa[k], b = f.fe_sigma_int_MPa[k];
      int n = std::snprintf(buf, sizeof buf, "%d,%d,%.4f,%.4f,%.6g,%.6g,%.6g,%d", i, j,
                            g.x(i) * 1e6, g.y(j) * 1e6, a, b, a - b, int(mask[k]));
      if (plastic)
        n += std::snprintf(buf + n, sizeof buf - std::size_t(n), ",%.6g,%.6g",
                           f.mca_eq_plastic_strain[k], f.fe_eq_plastic_strain[k]);
      out << buf << '\n';
    }
  io::check_written(out, file);
}

/// Values of a field in MPa as Pa (NaN stays NaN).
std::vector<double> pascal(const std::vector<double>& mpa) {
  std::vector<double> v(mpa);
  for (auto& x : v) x *= 1e6;
  return v;
}

/// The FE's regular grid (grid.csv, x fastest, row 0 at the bottom) as the operator's field; the
/// geometry and resolution from the FE summary.
mixture::GridField fe_grid_field(const Table& grid, const PointField& values,
                                 const nlohmann::json& fe_summary, const fs::path& fe_dir) {
  const nlohmann::json g = at(fe_summary, "/results/bending/postprocess/grid");
  const nlohmann::json res =
      at(fe_summary, "/results/bending/postprocess/interface_gradient/field_resolution_um");
  if (!g.is_object() || !res.is_number())
    throw io::InputError(io::input_message((fe_dir / "summary.json").string(),
                                           "results.bending.postprocess",
                                           "no grid geometry or interface-gradient resolution",
                                           "the summary of a cermet-fe bending run"));
  mixture::GridField f;
  f.nx = g.at("nx").get<int>();
  f.ny = g.at("ny").get<int>();
  f.spacing_m = g.at("spacing_um").get<double>() * 1e-6;
  f.x0_m = g.at("origin_um")[0].get<double>() * 1e-6;
  f.y0_m = g.at("origin_um")[1].get<double>() * 1e-6;
  f.resolution_m = res.get<double>() * 1e-6;
  if (grid.rows() != f.size())
    throw io::InputError(io::input_message(grid.file().string(), "rows",
                                           std::to_string(grid.rows()) + " rows for a " +
                                               std::to_string(f.nx) + " x " + std::to_string(f.ny) +
                                               " grid",
                                           "one row per grid point"));
  f.value = pascal(values.value);
  return f;
}

}  // namespace

nlohmann::json compare_bending(const fs::path& mca_dir, const fs::path& fe_dir,
                               const fs::path& phase_map, const BendingComparisonSettings& s,
                               const fs::path& out_dir) {
  const Table mca = Table::read_csv(mca_dir / "stress_at_comparison_angle.csv");
  const Table fe_grid = Table::read_csv(fe_dir / "grid.csv");
  const Table fe_points = Table::read_csv(fe_dir / "samples.csv");
  const nlohmann::json mca_summary = read_json(mca_dir / "summary.json");
  const nlohmann::json fe_summary = read_json(fe_dir / "summary.json");
  if (fe_points.rows() != mca.rows())
    throw io::InputError(
        io::input_message((fe_dir / "samples.csv").string(), "fe.sample_points",
                          std::to_string(fe_points.rows()) + " samples for " +
                              std::to_string(mca.rows()) + " automata",
                          "the FE sampled at every automaton centre of " +
                              (mca_dir / "stress_at_comparison_angle.csv").string()));

  // Reference coordinates: the FE is small-strain, its field lives on the undeformed specimen.
  const PointField mca_field = column_field(mca, "x_ref_um", "y_ref_um", "sigma_int_MPa");
  PointField fe_field = column_field(fe_grid, "x_um", "y_um", "sigma_int_MPa");
  drop_not_found(fe_field, fe_grid);
  PointField fe_at_automata = mca_field;  // FE values at the automaton centres
  fe_at_automata.value = fe_points.column("sigma_int_MPa");
  drop_not_found(fe_at_automata, fe_points);

  const Grid grid = specimen_grid(s.width_m, s.height_m, s.grid_spacing_m);
  const Region region{s.width_m, s.height_m, s.cylinders, s.clearance_m};
  const auto mask = region_mask(grid, region);
  const double separation = 4.0 * s.smoothing_length_m;

  SmoothedFields smoothed;
  smoothed.mca_sigma_int_MPa = smooth_onto_grid(mca_field, grid, s.smoothing_length_m);
  smoothed.fe_sigma_int_MPa = smooth_onto_grid(fe_field, grid, s.smoothing_length_m);
  const auto& mca_smooth = smoothed.mca_sigma_int_MPa;
  const auto& fe_smooth = smoothed.fe_sigma_int_MPa;
  // The plastic zones: the same kernel on each solver's equivalent plastic strain.
  const bool plastic = mca.has("eq_plastic_strain") && fe_grid.has("eq_plastic_strain");
  nlohmann::json plastic_json = nullptr;
  if (plastic) {
    const PointField mca_ep = column_field(mca, "x_ref_um", "y_ref_um", "eq_plastic_strain");
    PointField fe_ep = column_field(fe_grid, "x_um", "y_um", "eq_plastic_strain");
    drop_not_found(fe_ep, fe_grid);
    smoothed.mca_eq_plastic_strain = smooth_onto_grid(mca_ep, grid, s.smoothing_length_m);
    smoothed.fe_eq_plastic_strain = smooth_onto_grid(fe_ep, grid, s.smoothing_length_m);
    std::vector<std::uint8_t> everywhere(grid.size(), 1);
    const auto max_of = [](const std::vector<double>& v) {
      double m = 0;
      for (double x : v)
        if (std::isfinite(x)) m = std::max(m, x);
      return m;
    };
    plastic_json = {
        {"rule",
         "eq_plastic_strain of each solver smoothed with the sigma_int kernel; a grid point is "
         "plastic where the smoothed value exceeds threshold_eq_plastic_strain"},
        {"compared_region",
         to_json(zone_overlap(smoothed.mca_eq_plastic_strain, smoothed.fe_eq_plastic_strain, mask,
                              s.plastic_threshold),
                 "mca", "fe")},
        {"whole_specimen",
         to_json(zone_overlap(smoothed.mca_eq_plastic_strain, smoothed.fe_eq_plastic_strain,
                              everywhere, s.plastic_threshold),
                 "mca", "fe")},
        {"max_smoothed_eq_plastic_strain",
         {{"mca", max_of(smoothed.mca_eq_plastic_strain)},
          {"fe", max_of(smoothed.fe_eq_plastic_strain)}}},
        {"max_eq_plastic_strain", {{"mca", max_of(mca_ep.value)}, {"fe", max_of(fe_ep.value)}}}};
  }
  const auto main = compare_on_grid(grid, mca_smooth, fe_smooth, mask, s.extremes, separation);
  // The same kernel on the FE values at the automaton centres: what remains of the difference
  // when both fields are sampled at the same points (the sampling's share of it).
  const auto same_points = compare_on_grid(
      grid, mca_smooth, smooth_onto_grid(fe_at_automata, grid, s.smoothing_length_m), mask,
      s.extremes, separation);
  fs::create_directories(out_dir);
  write_fields_csv(out_dir / "fields.csv", grid, smoothed, mask);

  nlohmann::json sensitivity = nlohmann::json::array();
  for (double l : s.sensitivity_lengths_m) {
    const auto d = compare_on_grid(grid, smooth_onto_grid(mca_field, grid, l),
                                   smooth_onto_grid(fe_field, grid, l), mask, 0, 0);
    sensitivity.push_back({{"smoothing_length_um", l * 1e6},
                           {"smoothing_length_d", l / s.automaton_size_m},
                           {"relative_l2", d.relative_l2},
                           {"pearson", d.pearson}});
  }

  // Interface gradients: the one operator on both fields, over the same paths of the same map,
  // with the same derivative length — the coarser of the two resolutions
  // (docs/theory/interface-gradient.md §3). The MCA values at the automaton centres go onto the
  // map's pixel grid by linear interpolation on the lattice triangles; the FE's grid is read as
  // it is. The FE sampled at the automaton centres, treated as the MCA's field is, tells how much
  // of a difference is the sampling (diagnostic).
  const mixture::PhaseMap map = mixture::read_phase_map_hdf5(phase_map);
  const double d = s.automaton_size_m;
  const mixture::GridField pixels = mixture::pixel_centre_grid(map, s.gradient_region);
  const auto lattice_field = [&](const PointField& f) {
    return mixture::grid_field_from_points(f.x_m, f.y_m, pascal(f.value),
                                           mixture::hexagonal_neighbour_distance(d), d, pixels);
  };
  const mixture::GridField fe_gradient_field = fe_grid_field(fe_grid, fe_field, fe_summary, fe_dir);
  const double h = std::max(d, fe_gradient_field.resolution_m);
  const auto gradient = [&](const mixture::GridField& f) {
    return mixture::to_json(mixture::interface_gradient(
        map, f, scene::gradient_settings(s.gradient_metric, h), s.gradient_region));
  };
  nlohmann::json j;
  j["angles_deg"] = {{"mca", at(mca_summary, "/results/comparison_state/bending_angle_deg")},
                     {"fe", at(fe_summary, "/results/bending/final/bending_angle_deg")}};
  j["smoothing"] = {
      {"kernel",
       "Gaussian, standard deviation l, normalised weights (local weighted mean), "
       "sources within 3 l"},
      {"length_um", s.smoothing_length_m * 1e6},
      {"length_d", s.smoothing_length_m / s.automaton_size_m},
      {"automaton_size_um", s.automaton_size_m * 1e6},
      {"grid", {{"nx", grid.nx}, {"ny", grid.ny}, {"spacing_um", grid.spacing_m * 1e6}}},
      {"sources",
       {{"mca", "sigma_int of every automaton at its reference centre"},
        {"fe", "sigma_int on the FE's regular grid (grid.csv)"}}}};
  j["region"] = {{"clearance_um", s.clearance_m * 1e6},
                 {"rule",
                  "inside the specimen and at least clearance_um from the surface of every "
                  "support and of the mandrel (reference positions)"},
                 {"grid_points", main.points}};
  j["sigma_int"] = to_json(main, "mca", "fe", region);
  j["sigma_int_fe_at_automata"] = to_json(same_points, "mca", "fe", region);
  j["sensitivity"] = sensitivity;
  j["interface_gradient"] = {
      {"rule",
       "the one operator on both fields: same map, same paths, derivative length h = the coarser "
       "resolution (MCA: automaton size; FE: the larger of its grid spacing and cell size); "
       "docs/theory/interface-gradient.md"},
      {"length_scale_um", h * 1e6},
      {"phase_map", phase_map.string()},
      {"mca", gradient(lattice_field(mca_field))},
      {"fe", gradient(fe_gradient_field)},
      {"fe_at_automata", gradient(lattice_field(fe_at_automata))},
      {"mca_native", at(mca_summary, "/results/comparison_state/interface_gradient")},
      {"fe_native", at(fe_summary, "/results/bending/postprocess/interface_gradient")}};
  j["plastic"] = plastic_json;
  // The load curves up to the comparison angle: the FE's quasi-static curve is the reference;
  // the MCA's is dynamic (it rings about the quasi-static curve at the specimen's period).
  const CurveDifference load =
      compare_curves(force_angle_curve(Table::read_csv(mca_dir / "series.csv")),
                     force_angle_curve(Table::read_csv(fe_dir / "load_curve.csv")),
                     0.5 * s.comparison_angle_deg, s.comparison_angle_deg);
  j["load_curve"] = {
      {"rule",
       "mandrel force per unit thickness against the bending angle, linearly interpolated; "
       "relative difference (MCA - FE)/FE at the comparison angle, and the largest |MCA - FE| "
       "over the second half of the angle range divided by the FE force at the comparison angle"},
      {"angle_deg", load.x_end},
      {"mca_force_N_per_m", number(load.a_end)},
      {"fe_force_N_per_m", number(load.b_end)},
      {"relative_difference_at_angle", number(load.relative_difference_end)},
      {"max_difference_over_force_at_angle", number(load.max_difference_over_end)},
      {"samples", load.samples}};
  j["files"] = {{"fields", "fields.csv"}};
  return j;
}

nlohmann::json interface_gradient_ratios(const nlohmann::json& narrow, const nlohmann::json& wide) {
  // Medians of the per-path maxima: a few paths at particle corners and necks carry gradients
  // several times the typical one; the median is what the maps of Fig. 8 show.
  const auto r = [&](const std::string& pointer) {
    const double v = ratio(at(narrow, pointer), at(wide, pointer));
    return nlohmann::json{{"narrow", at(narrow, pointer)},
                          {"wide", at(wide, pointer)},
                          {"ratio_narrow_to_wide", number(v)}};
  };
  const auto max_median = [&](const std::string& field) {
    return r("/interface_gradient/" + field + "/path_max_MPa_per_um/median");
  };
  const auto mean_mean = [&](const std::string& field) {
    return r("/interface_gradient/" + field + "/path_mean_MPa_per_um/mean");
  };
  return {{"mca", max_median("mca")},
          {"fe", max_median("fe")},
          {"fe_at_automata", max_median("fe_at_automata")},
          {"mca_native", max_median("mca_native")},
          {"fe_native", max_median("fe_native")},
          {"mca_path_mean", mean_mean("mca")},
          {"fe_path_mean", mean_mean("fe")},
          {"statistic",
           "median over the paths of each path's largest |d sigma_int / dn| (path_mean: mean over "
           "the paths of each path's mean); mca/fe/fe_at_automata at the common derivative length, "
           "*_native at each solver's own resolution"}};
}

nlohmann::json compare_rve(const fs::path& mca_dir, const fs::path& fe_dir,
                           const RveComparisonSettings& s) {
  const nlohmann::json mca = read_json(mca_dir / "summary.json");
  const nlohmann::json fe = read_json(fe_dir / "summary.json");
  const Table series = Table::read_csv(mca_dir / "series.csv");
  const LinearFit mca_slope = hardening_slope(
      series.column("axial_strain"), series.column("stress_grips_MPa"), s.slope_fit_from_strain);
  const auto mca_E = at(mca, "/results/apparent_modulus_GPa");
  const auto fe_E = at(fe, "/results/rve/main/effective_stiffness/uniaxial_modulus_GPa");
  const auto fe_H = at(fe, "/results/rve/main/uniaxial/hardening_slope_GPa");
  const double mca_H = mca_slope.points >= 2 ? mca_slope.slope * 1e-3 : NAN;  // MPa → GPa
  const double dE = ratio(mca_E, fe_E) - 1.0;
  const double dH = fe_H.is_number() ? mca_H / fe_H.get<double>() - 1.0 : NAN;
  return {
      {"youngs_modulus_GPa",
       {{"mca", mca_E},
        {"fe", fe_E},
        {"relative_difference", number(dE)},
        {"mca_rule",
         "least-squares slope of grip stress vs gauge strain over 1e-4 <= |e| <= "
         "5e-4 (cermet-mca uniaxial)"},
        {"fe_rule", "1 / S_11 of the periodic effective stiffness (plane model of the scene)"}}},
      {"hardening_slope_GPa",
       {{"mca", number(mca_H)},
        {"fe", fe_H},
        {"relative_difference", number(dH)},
        {"fit_from_strain", s.slope_fit_from_strain},
        {"mca_fit", to_json(mca_slope, "MPa")},
        {"rule",
         "least-squares slope of axial stress vs axial strain from fit_from_strain to "
         "the end of the curve (the FE's rve.slope_fit_start rule, applied to both)"}}},
      {"mca_effective_height_um", at(mca, "/results/effective_height_um")},
      {"fe_window", at(fe, "/results/phase_map")}};
}

nlohmann::json compare_stiffness(const fs::path& mca_dir, const fs::path& fe_dir,
                                 double angle_min_deg, double angle_max_deg) {
  const LinearFit mca =
      bending_stiffness(Table::read_csv(mca_dir / "series.csv"), angle_min_deg, angle_max_deg);
  const LinearFit fe =
      bending_stiffness(Table::read_csv(fe_dir / "load_curve.csv"), angle_min_deg, angle_max_deg);
  const double r = mca.points >= 2 && fe.points >= 2 && mca.slope != 0 ? fe.slope / mca.slope : NAN;
  return {{"rule",
           "least-squares slope (with intercept) of mandrel force per unit thickness vs "
           "mandrel deflection over the bending-angle window, rows before the first "
           "broken bond; N/m per um"},
          {"angle_window_deg", {angle_min_deg, angle_max_deg}},
          {"mca", to_json(mca, "N_per_m_per_um")},
          {"fe_homogeneous", to_json(fe, "N_per_m_per_um")},
          {"ratio_fe_to_mca", number(r)}};
}

}  // namespace cermet::compare
