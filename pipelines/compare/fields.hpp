#pragma once
// Two stress-intensity fields on one grid: the MCA's (one value per automaton, an average over
// the automaton) and the FE's (point values on a fine grid or at given points) are each smoothed
// with one Gaussian kernel onto one regular grid, then compared where both are meaningful —
// inside the specimen and away from the load points, whose contact stresses neither model is
// meant to resolve alike.
//
// Smoothing: σ̃(x) = Σ w_k σ_k / Σ w_k,  w_k = exp(−|x − x_k|²/(2ℓ²)), ℓ the smoothing length
// (the Gaussian's standard deviation), sources within 3ℓ. Normalising by Σ w_k makes the kernel
// a local weighted mean, so that sources of different density (automata vs a fine FE grid) and
// the truncation at the specimen's faces are treated alike.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace cermet::compare {

/// Scattered samples of a scalar field (reference coordinates, m).
struct PointField {
  std::vector<double> x_m, y_m, value;
  std::size_t size() const { return value.size(); }
};

/// Cell-centred regular grid over [x0, x0 + nx·h] × [y0, y0 + ny·h]; x fastest, row 0 at y0.
struct Grid {
  double x0_m = 0, y0_m = 0, spacing_m = 0;
  int nx = 0, ny = 0;
  double x(int i) const { return x0_m + (i + 0.5) * spacing_m; }
  double y(int j) const { return y0_m + (j + 0.5) * spacing_m; }
  std::size_t size() const { return std::size_t(nx) * std::size_t(ny); }
  std::size_t index(int i, int j) const {
    return std::size_t(j) * std::size_t(nx) + std::size_t(i);
  }
};
/// The grid over a W × H specimen: spacing H/round(H/h) (rows fill the height exactly, where the
/// bending stress peaks), columns round(W/spacing) centred on the width.
Grid specimen_grid(double width_m, double height_m, double spacing_m);

/// The Gaussian-smoothed field on the grid (NaN where no source lies within 3ℓ).
std::vector<double> smooth_onto_grid(const PointField& field, const Grid& grid, double length_m);

/// A rigid cylinder of the bending fixture in reference coordinates.
struct Cylinder {
  std::string name;
  double x_m = 0, y_m = 0, radius_m = 0;
};

/// Where the fields are compared: inside the specimen, at least `clearance_m` from the surface of
/// every cylinder.
struct Region {
  double width_m = 0, height_m = 0;
  std::vector<Cylinder> cylinders;
  double clearance_m = 0;
  bool contains(double x, double y) const;
  /// Distance from (x, y) to the nearest cylinder surface, and which one.
  std::pair<double, std::string> nearest_cylinder(double x, double y) const;
};

/// The grid points of `grid` inside `region` (a mask, 1 = compared).
std::vector<std::uint8_t> region_mask(const Grid& grid, const Region& region);

struct FieldDifference {
  std::size_t points = 0;
  double relative_l2 = 0;  ///< ‖a − b‖₂ / ‖b‖₂ over the compared points (b the reference)
  double pearson = 0;      ///< correlation of a and b over the compared points
  double mean_a = 0, mean_b = 0, max_a = 0, max_b = 0;
  double rms_difference = 0, max_abs_difference = 0;
  struct Extreme {
    double x_m = 0, y_m = 0, a = 0, b = 0;
  };
  /// The largest |a − b|, each at least `separation` from the previous ones (distinct places).
  std::vector<Extreme> largest;
};

/// Compares `a` against the reference `b` at the grid points where mask = 1 and both are finite.
FieldDifference compare_on_grid(const Grid& grid, const std::vector<double>& a,
                                const std::vector<double>& b, const std::vector<std::uint8_t>& mask,
                                std::size_t extremes, double separation_m);

/// The JSON form (MPa values, μm positions); `a_name`/`b_name` label the fields.
nlohmann::json to_json(const FieldDifference& d, const std::string& a_name,
                       const std::string& b_name, const Region& region);

}  // namespace cermet::compare
