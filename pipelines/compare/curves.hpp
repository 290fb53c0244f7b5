#pragma once
// Slopes of the solvers' load curves, by one least-squares rule for both, so that a difference is
// the solvers' and not the fits':
//  * bending stiffness: mandrel force per unit thickness against mandrel deflection over a window
//    of bending angles, before the first broken bond (MCA series.csv, FE load_curve.csv: columns
//    bending_angle_deg, deflection_um, force_N_per_m; broken_* where the solver breaks bonds);
//  * hardening slope: axial stress against axial strain from a fraction of the final strain on
//    (the FE RVE's rule, rve.slope_fit_start).
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/table.hpp"

namespace cermet::compare {

struct LinearFit {
  double slope = 0, intercept = 0;
  std::size_t points = 0;
  double x_min = 0, x_max = 0;
};

/// Least-squares line through the points (x_k, y_k) with use[k]; 0 points → slope 0.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<bool>& use);

/// Bending stiffness: the slope of force vs deflection over angle_min ≤ α ≤ angle_max, rows
/// before the first broken bond. With an intercept, so that the few rows in which the mandrel
/// is still settling onto the specimen shift the line but do not tilt it.
LinearFit bending_stiffness(const Table& curve, double angle_min_deg, double angle_max_deg);

/// Hardening slope of a stress–strain curve: points with |strain| ≥ from_strain.
LinearFit hardening_slope(const std::vector<double>& strain, const std::vector<double>& stress,
                          double from_strain);

nlohmann::json to_json(const LinearFit& f, const std::string& slope_unit);

/// A sampled curve y(x) with increasing x.
struct Curve {
  std::vector<double> x, y;
};
/// y at x by linear interpolation; NaN outside [x_front, x_back].
double interpolate(const Curve& c, double x);

/// Two load curves on one abscissa window: b is the reference. The relative differences are
/// (a − b)/b at the end of the window and, over `samples` equally spaced abscissae in
/// [x_min, x_max], the largest |a − b| / |b(x_max)| (normalised by the end value, so that the
/// small loads near the start do not dominate).
struct CurveDifference {
  double x_end = 0, a_end = NAN, b_end = NAN;
  double relative_difference_end = NAN;
  double max_difference_over_end = NAN;
  int samples = 0;
};
CurveDifference compare_curves(const Curve& a, const Curve& b, double x_min, double x_max,
                               int samples = 50);

/// The mandrel force per unit thickness against the bending angle, up to (and excluding) the
/// first broken bond (columns bending_angle_deg, force_N_per_m, broken_* where present).
Curve force_angle_curve(const Table& curve);

}  // namespace cermet::compare
