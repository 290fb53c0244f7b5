#pragma once
// The interface-gradient operator both solvers and their comparison use (docs/theory/
// interface-gradient.md): from every particle's c = 1 surface, a straight path along the outward
// normal, from a stated distance inside the particle through the graded zone into pure binder;
// along it the central difference of the stress intensity over a stated length h,
//     D_h(s) = [σ_int(x(s + h/2)) − σ_int(x(s − h/2))] / h,
// and per path the largest and the mean |D_h|; then statistics over the paths of a region.
//
// The field comes as values on a regular grid, read by bilinear interpolation. Scattered values
// (one per MCA automaton) are first interpolated onto such a grid, linearly on the triangles of
// neighbouring points (grid_field_from_points). Both interpolations reproduce linear fields
// exactly, so a linear ramp is measured at its slope whatever the input form.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mixture/gradient_region.hpp"
#include "cermet/mixture/phase_map.hpp"

namespace cermet::mixture {

/// A scalar field on a cell-centred regular grid: node (i, j) at (x0 + (i + ½)h, y0 + (j + ½)h),
/// x fastest, row 0 at the bottom (the phase map's and the FE grid's layout); NaN: no value.
struct GridField {
  double x0_m = 0, y0_m = 0, spacing_m = 0;
  int nx = 0, ny = 0;
  std::vector<double> value;
  /// The finest length the field resolves: the automaton size for MCA values, the larger of the
  /// sampling spacing and the cell size for FE values. No derivative is taken over less.
  double resolution_m = 0;

  double x(int i) const { return x0_m + (i + 0.5) * spacing_m; }
  double y(int j) const { return y0_m + (j + 0.5) * spacing_m; }
  std::size_t size() const { return std::size_t(nx) * std::size_t(ny); }
  std::size_t index(int i, int j) const {
    return std::size_t(j) * std::size_t(nx) + std::size_t(i);
  }
  /// Bilinear interpolation between the four nodes around (x, y); NaN outside the hull of the
  /// node centres or where one of the four has no value (no extrapolation).
  double at(double x_m, double y_m) const;
};

/// The grid of the map's pixel centres over the region's bounding box (clipped to the map), no
/// values yet: the grid scattered values are interpolated onto (finer than any field resolved
/// here, so that the bilinear re-reading adds no smoothing of its own beyond a pixel).
GridField pixel_centre_grid(const PhaseMap& map, const GradientRegion& region);

/// Neighbour distance for points on a hexagonal packing of spacing d: the first shell lies at d,
/// the next at √3·d; 1.1·d takes the first only, with room for rounded coordinates.
inline double hexagonal_neighbour_distance(double spacing_m) { return 1.1 * spacing_m; }

/// Fills `grid` (geometry given, values ignored) from scattered values: at every node, linear
/// (barycentric) interpolation on a triangle of three mutually neighbouring points (distances
/// ≤ `neighbour_distance_m`) that contains the node; the triangles are the fans around each
/// point of its angularly consecutive neighbours, tried from the point nearest to the node
/// outward. NaN where no such triangle contains the node (outside the points' hull, at holes) or
/// one of its values is not finite. `resolution_m` is stored in the result.
GridField grid_field_from_points(const std::vector<double>& x_m, const std::vector<double>& y_m,
                                 const std::vector<double>& value, double neighbour_distance_m,
                                 double resolution_m, GridField grid);

struct InterfaceGradientSettings {
  double length_scale_m = 0;  ///< h of D_h; at least the field's resolution
  double inside_m = 0;        ///< paths start this far inside the c = 1 surface (s = −inside)
  double zone_width_m = 0;    ///< the widest graded zone compared: paths end at s = zone + outside
  double outside_m = 0;       ///< beyond the zone, into pure binder
  int steps_per_length = 8;   ///< sampling step along the path: h / steps_per_length (even)
  /// Standard deviation of the Gaussian that smooths the particle's pixel indicator for the normal
  /// (0: three pixels; §2.2).
  double normal_smoothing_m = 0;
};

/// One path.
struct GradientPath {
  double x_m = 0, y_m = 0;  ///< anchor: midpoint of a pixel edge of the particle's c = 1 surface
  double nx = 0, ny = 0;    ///< unit outward normal
  std::int32_t particle = -1;
  double length_m = 0;          ///< walked length from s = −inside (the full length unless cut)
  double max_Pa_per_m = 0;      ///< largest |D_h| over the path
  double mean_Pa_per_m = 0;     ///< mean |D_h| over the path's derivative positions
  bool full_length = false;     ///< reached s = zone + outside
  bool reaches_binder = false;  ///< one of its samples lies in a pure-binder pixel (c = 0)
  bool ends_in_zone = false;  ///< full length, but its end still in a graded pixel of its particle
};

struct InterfaceGradientResult {
  InterfaceGradientSettings settings;
  double step_m = 0, normal_smoothing_m = 0, field_resolution_m = 0;
  GradientRegion region;
  std::size_t anchors = 0;  ///< surface edges in the region
  std::size_t dropped = 0;  ///< anchors whose path is shorter than one derivative length
  std::vector<GradientPath> paths;
};

/// The operator (docs/theory/interface-gradient.md §2). A path is walked in steps from
/// s = −inside to s = zone + outside and ends early at the first point outside the map, outside
/// the region, outside the particle's territory (the pixels nearer to it than to any other
/// particle) or where the field has no value. Throws std::invalid_argument when h is below the
/// field's resolution or the settings are not positive.
InterfaceGradientResult interface_gradient(const PhaseMap& map, const GridField& field,
                                           const InterfaceGradientSettings& settings,
                                           const GradientRegion& region);

/// Settings, counts and statistics (MPa/μm): path_max_MPa_per_um {count, median, mean, q25, q75,
/// max} over the per-path maxima, path_mean_MPa_per_um {count, mean, median} over the per-path
/// means.
nlohmann::json to_json(const InterfaceGradientResult& result);

/// One row per path: anchor, normal, particle, length, max and mean |D_h| (MPa/μm), flags.
void write_gradient_paths_csv(const std::filesystem::path& file,
                              const InterfaceGradientResult& result);

}  // namespace cermet::mixture
