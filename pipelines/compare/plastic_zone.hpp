#pragma once
// Where the two solvers put the plastic zone. Each solver's equivalent plastic strain ε̄_p is
// smoothed onto the comparison grid with the kernel of the σ_int maps (compare/fields.hpp); a
// grid point is plastic where the smoothed ε̄_p exceeds a threshold. The zones are compared by
// their area fractions and by intersection over union (Jaccard index) over the compared region:
// IoU = |A ∩ B| / |A ∪ B|, 1 for identical zones, 0 for disjoint ones, and for two equal discs of
// radius R whose centres are d apart 2·lens/(2πR² − lens), lens = 2R²acos(d/2R) − (d/2)√(4R² − d²).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace cermet::compare {

struct ZoneOverlap {
  double threshold = 0;    ///< ε̄_p above which a grid point is plastic
  std::size_t points = 0;  ///< compared grid points (mask = 1, both values finite)
  std::size_t in_a = 0, in_b = 0, in_both = 0, in_either = 0;
  double area_fraction_a() const { return points > 0 ? double(in_a) / double(points) : 0.0; }
  double area_fraction_b() const { return points > 0 ? double(in_b) / double(points) : 0.0; }
  /// |A ∩ B| / |A ∪ B|; NaN when neither field is plastic anywhere (nothing to compare).
  double intersection_over_union() const;
};

/// The zones {a > threshold} and {b > threshold} over the grid points with mask = 1 at which both
/// values are finite.
ZoneOverlap zone_overlap(const std::vector<double>& a, const std::vector<double>& b,
                         const std::vector<std::uint8_t>& mask, double threshold);

/// JSON form; `a_name`/`b_name` label the fields.
nlohmann::json to_json(const ZoneOverlap& z, const char* a_name, const char* b_name);

}  // namespace cermet::compare
