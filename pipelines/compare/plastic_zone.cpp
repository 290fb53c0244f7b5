#include "compare/plastic_zone.hpp"

#include <cmath>

namespace cermet::compare {

double ZoneOverlap::intersection_over_union() const {
  return in_either > 0 ? double(in_both) / double(in_either) : NAN;
}

ZoneOverlap zone_overlap(const std::vector<double>& a, const std::vector<double>& b,
                         const std::vector<std::uint8_t>& mask, double threshold) {
  ZoneOverlap z;
  z.threshold = threshold;
  for (std::size_t k = 0; k < mask.size(); ++k) {
    if (!mask[k] || !std::isfinite(a[k]) || !std::isfinite(b[k])) continue;
    ++z.points;
    const bool pa = a[k] > threshold, pb = b[k] > threshold;
    z.in_a += pa;
    z.in_b += pb;
    z.in_both += pa && pb;
    z.in_either += pa || pb;
  }
  return z;
}

nlohmann::json to_json(const ZoneOverlap& z, const char* a_name, const char* b_name) {
  const double iou = z.intersection_over_union();
  return {{"threshold_eq_plastic_strain", z.threshold},
          {"grid_points", z.points},
          {std::string("area_fraction_") + a_name, z.area_fraction_a()},
          {std::string("area_fraction_") + b_name, z.area_fraction_b()},
          {"points_in_both", z.in_both},
          {"points_in_either", z.in_either},
          {"intersection_over_union",
           std::isfinite(iou) ? nlohmann::json(iou) : nlohmann::json(nullptr)}};
}

}  // namespace cermet::compare
