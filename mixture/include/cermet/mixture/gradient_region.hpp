#pragma once
// Where the interface-gradient operator's paths may run (docs/theory/interface-gradient.md §3.3):
// a box minus discs (the load points with their clearance). Its own header, so that the settings
// that carry a region need not see the operator.
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

namespace cermet::mixture {

/// Excluded disc of a region (a load point with its clearance).
struct Disc {
  double x_m = 0, y_m = 0, radius_m = 0;
};

/// Where paths may run: inside the box, outside every disc (default: everywhere).
struct GradientRegion {
  double x_min_m = -std::numeric_limits<double>::infinity();
  double x_max_m = std::numeric_limits<double>::infinity();
  double y_min_m = -std::numeric_limits<double>::infinity();
  double y_max_m = std::numeric_limits<double>::infinity();
  std::vector<Disc> excluded;
  bool contains(double x_m, double y_m) const;
};
nlohmann::json to_json(const GradientRegion& region);

}  // namespace cermet::mixture
