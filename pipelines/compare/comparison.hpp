#pragma once
// The MCA–FE comparison, from the files the two solvers write (docs/theory/file-contract.md §1: the
// stages talk through files; this library reads neither solver's code):
//  * bending at the pre-fracture comparison angle: σ_int maps smoothed onto one grid, relative L2
//    difference, Pearson correlation, largest differences and where; the interface-gradient
//    operator (cermet/mixture/interface_gradient.hpp) on both fields with one derivative length;
//  * RVE: effective Young's modulus and hardening slope, MCA uniaxial run on the window against
//    the FE periodic homogenisation;
//  * multiscale: the initial bending stiffness of the heterogeneous MCA specimen against an FE
//    homogeneous beam carrying the RVE's effective properties.
//  * elastic-plastic state: the equivalent plastic strain maps, each solver's plastic-zone area
//    fraction and their intersection over union (compare/plastic_zone.hpp); the load curves
//    (mandrel force against bending angle) up to the comparison angle.
// Every check carries its tolerance and why; the numbers are reported, never tuned for.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mixture/interface_gradient.hpp"
#include "cermet/scene/interface_metric.hpp"
#include "compare/fields.hpp"

namespace cermet::compare {

struct BendingComparisonSettings {
  double width_m = 130e-6, height_m = 24e-6;
  std::vector<Cylinder> cylinders;  ///< supports and mandrel, reference positions
  double automaton_size_m = 1e-6;
  double smoothing_length_m = 2e-6;           ///< Gaussian standard deviation ℓ
  std::vector<double> sensitivity_lengths_m;  ///< further ℓ reported (not checked)
  double grid_spacing_m = 0.5e-6;
  double clearance_m = 24e-6;  ///< compared points lie at least this far from every cylinder
  scene::InterfaceMetricSettings gradient_metric;  ///< the solvers' own interface-metric keys
  mixture::GradientRegion gradient_region;         ///< and the region they build from them
  std::size_t extremes = 5;
  /// A grid point is plastic where the smoothed equivalent plastic strain exceeds this
  /// (compare/plastic_zone.hpp).
  double plastic_threshold = 2e-4;
  double comparison_angle_deg = 3.5;  ///< the load curves are compared up to this angle
};

/// Compares the MCA state at the comparison angle (mca_dir/stress_at_comparison_angle.csv)
/// with the FE bending run (fe_dir/grid.csv on its grid, fe_dir/samples.csv at the automaton
/// centres, in the order of the MCA file) on the phase map both ran (`phase_map`, HDF5). Writes
/// out_dir/fields.csv (grid, both smoothed fields, their difference, the mask; and both smoothed
/// equivalent plastic strains when both solvers report one) for the report's maps. Throws
/// io::InputError on missing files.
nlohmann::json compare_bending(const std::filesystem::path& mca_dir,
                               const std::filesystem::path& fe_dir,
                               const std::filesystem::path& phase_map,
                               const BendingComparisonSettings& settings,
                               const std::filesystem::path& out_dir);

/// The narrow/wide ratios of the interface-gradient operator's median of path maxima (and mean
/// of path means) on each field (from two compare_bending results).
nlohmann::json interface_gradient_ratios(const nlohmann::json& narrow, const nlohmann::json& wide);

struct RveComparisonSettings {
  double slope_fit_from_strain = 0.005;  ///< the FE's rve.slope_fit_start × rve.max_strain
};
/// MCA uniaxial run on the RVE window (mca_dir: summary.json apparent_modulus_GPa, series.csv
/// axial_strain and stress_grips_MPa) against the FE RVE (fe_dir/summary.json).
nlohmann::json compare_rve(const std::filesystem::path& mca_dir,
                           const std::filesystem::path& fe_dir,
                           const RveComparisonSettings& settings);

/// Initial bending stiffness of the MCA run (mca_dir/series.csv) against the FE homogeneous
/// beam (fe_dir/load_curve.csv), both fitted over the same angle window.
nlohmann::json compare_stiffness(const std::filesystem::path& mca_dir,
                                 const std::filesystem::path& fe_dir, double angle_min_deg,
                                 double angle_max_deg);

/// A check: {name, value, relation, tolerance, passed, why}. relation is "<=" or ">=".
nlohmann::json make_check(const std::string& name, double value, const std::string& relation,
                          double tolerance, const std::string& why);

/// Reads a JSON file; throws io::InputError naming it.
nlohmann::json read_json(const std::filesystem::path& file);

}  // namespace cermet::compare
