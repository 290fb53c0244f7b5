#include "pipeline/derived_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mca/lattice.hpp"
#include "compare/table.hpp"

namespace cermet::pipeline {

namespace fs = std::filesystem;

std::array<int, 4> window_pixels(double pixel_size_m, const std::array<double, 4>& w) {
  const auto px = [&](double um) { return int(std::lround(um * 1e-6 / pixel_size_m)); };
  return {px(w[0]), px(w[1]), std::max(1, px(w[2])), std::max(1, px(w[3]))};
}

mixture::PhaseMap crop_phase_map(const mixture::PhaseMap& map, const std::array<double, 4>& w) {
  const auto [ix0, iy0, nx, ny] = window_pixels(map.pixel_size_m, w);
  if (ix0 < 0 || iy0 < 0 || ix0 + nx > map.nx || iy0 + ny > map.ny)
    throw io::InputError(io::input_message("scene", "rve.window_um", "the window leaves the map",
                                           "a window inside the specimen"));
  mixture::PhaseMap out(nx, ny, map.pixel_size_m);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t s = map.index(ix0 + ix, iy0 + iy), d = out.index(ix, iy);
      out.phase[d] = map.phase[s];
      out.tic_fraction[d] = map.tic_fraction[s];
      out.nano_fraction[d] = map.nano_fraction[s];
      out.particle_id[d] = map.particle_id[s];
    }
  out.seed = map.seed;
  out.generator = {{"kind", "window"},
                   {"window_pixels", {ix0, iy0, nx, ny}},
                   {"window_um",
                    {ix0 * map.pixel_size_m * 1e6, iy0 * map.pixel_size_m * 1e6,
                     nx * map.pixel_size_m * 1e6, ny * map.pixel_size_m * 1e6}},
                   {"source", map.generator}};
  return out;
}

void write_sample_points(const fs::path& mca_state_csv, const fs::path& points_csv) {
  const auto t = compare::Table::read_csv(mca_state_csv);
  const auto& x = t.column("x_ref_um");
  const auto& y = t.column("y_ref_um");
  fs::create_directories(points_csv.parent_path());
  std::ofstream out(points_csv);
  out << "x_um,y_um\n";
  char buf[64];
  for (std::size_t k = 0; k < t.rows(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f,%.6f\n", x[k], y[k]);
    out << buf;
  }
  io::check_written(out, points_csv);
}

EffectiveElasticity effective_elasticity(const nlohmann::json& summary, scene::PlaneModel plane) {
  const nlohmann::json::json_pointer where("/results/rve/main/effective_stiffness");
  if (!summary.contains(where) || !summary.at(where).contains("voigt_GPa"))
    throw io::InputError(io::input_message("fe RVE summary.json", "rve.elastic_stiffness",
                                           "no effective stiffness",
                                           "rve.elastic_stiffness = true for the multiscale loop"));
  const auto& eff = summary.at(where);
  const auto& c = eff.at("voigt_GPa");
  // In-plane compliance S = C⁻¹ (3×3, Voigt with engineering shear); S11 and S12 need only the
  // cofactors of the first row.
  const auto C = [&](int i, int j) {
    return c.at(std::size_t(i)).at(std::size_t(j)).get<double>() * 1e9;
  };
  const double det = C(0, 0) * (C(1, 1) * C(2, 2) - C(1, 2) * C(2, 1)) -
                     C(0, 1) * (C(1, 0) * C(2, 2) - C(1, 2) * C(2, 0)) +
                     C(0, 2) * (C(1, 0) * C(2, 1) - C(1, 1) * C(2, 0));
  const double S11 = (C(1, 1) * C(2, 2) - C(1, 2) * C(2, 1)) / det;
  const double S12 = -(C(0, 1) * C(2, 2) - C(0, 2) * C(2, 1)) / det;
  double E = 1.0 / S11, nu = -S12 / S11;
  if (plane == scene::PlaneModel::PlaneStrain) {
    // In-plane constants of plane strain: E' = E/(1 − ν²), ν' = ν/(1 − ν).
    nu = nu / (1.0 + nu);
    E = E * (1.0 - nu * nu);
  }
  EffectiveElasticity e;
  e.youngs_modulus_Pa = E;
  e.poisson_ratio = nu;
  e.shear_modulus_rve_Pa = C(2, 2);
  e.shear_modulus_isotropic_Pa = E / (2.0 * (1.0 + nu));
  e.ceramic_area_fraction = eff.value("ceramic_area_fraction", 0.0);
  return e;
}

std::string effective_material_ini(const EffectiveElasticity& e, const mixture::Material& binder,
                                   const mixture::Material& ceramic) {
  const double f = e.ceramic_area_fraction;
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "# Effective medium of the RVE (cermet-pipeline, multiscale loop): elastic constants "
      "from the FE\n# periodic homogenisation; density mixed by area fraction %.4f; the "
      "plastic and strength values\n# are the binder's (the beam is elastic, they only "
      "keep the record valid).\n"
      "[material]\nname = effective_medium\nE_GPa = %.10g\npoisson_ratio = %.10g\n"
      "density_kg_per_m3 = %.10g\nyield_stress_MPa = %.10g\ntangent_modulus_GPa = "
      "%.10g\nultimate_strain = %.10g\ntensile_strength_MPa = %.10g\nstrength_ratio = "
      "%.10g\n",
      f, e.youngs_modulus_Pa * 1e-9, e.poisson_ratio,
      (1.0 - f) * binder.density_kg_per_m3 + f * ceramic.density_kg_per_m3,
      binder.yield_stress_Pa * 1e-6, binder.tangent_modulus_Pa * 1e-9, binder.ultimate_strain,
      binder.tensile_strength_Pa() * 1e-6, binder.strength_ratio);
  return buf;
}

BeamGeometry multiscale_beam(const scene::Specimen& specimen, double d, bool mca_effective_height) {
  BeamGeometry b;
  const auto lattice = mca::HexLattice::fill_rectangle(specimen.width_m, specimen.height_m, d);
  b.mca_rows = lattice.rows;
  // cermet-mca's convention (its uniaxial gauge and Timoshenko test): n rows of (√3/2)·d carry
  // load, the two free rows 5/6 of an interior one: (n − 1/3)·(√3/2)·d.
  b.height_m = mca_effective_height ? (lattice.rows - 1.0 / 3.0) * lattice.geometry.row_spacing_m()
                                    : specimen.height_m;
  const int rows = std::max(8, int(std::lround(b.height_m / 1e-6)));
  b.pixel_m = b.height_m / rows;
  b.width_m = std::lround(specimen.width_m / b.pixel_m) * b.pixel_m;
  return b;
}

}  // namespace cermet::pipeline
