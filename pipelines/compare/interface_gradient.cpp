#include "compare/interface_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace cermet::compare {

namespace {

/// Neighbours on the hexagonal lattice sit at d; the next shell at √3·d. 1.1·d takes the first
/// shell only, with room for the rounding of the CSV coordinates.
constexpr double kNeighbourReach = 1.1;

}  // namespace

bool GradientRegion::contains(double x, double y) const {
  if (x < x_min_m || x > x_max_m) return false;
  for (const auto& c : excluded)
    if (std::hypot(x - c.x_m, y - c.y_m) < c.radius_m + clearance_m) return false;
  return true;
}

std::vector<std::array<std::size_t, 2>> interface_pairs(const PointField& p,
                                                        const std::vector<double>& c, double d,
                                                        const GradientRegion& region) {
  // Bin the automata in cells of the neighbour reach: a pair lies in the same or adjacent cells.
  const double reach = kNeighbourReach * d;
  std::map<std::pair<long, long>, std::vector<std::size_t>> cells;
  const auto key = [&](std::size_t k) {
    return std::make_pair(long(std::floor(p.x_m[k] / reach)), long(std::floor(p.y_m[k] / reach)));
  };
  for (std::size_t k = 0; k < p.size(); ++k) cells[key(k)].push_back(k);
  std::vector<std::array<std::size_t, 2>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (c[i] < 1.0 || !region.contains(p.x_m[i], p.y_m[i])) continue;  // i: particle automaton
    const auto [ci, cj] = key(i);
    for (long dj = -1; dj <= 1; ++dj)
      for (long di = -1; di <= 1; ++di) {
        const auto it = cells.find({ci + di, cj + dj});
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          if (c[j] >= 1.0 || !region.contains(p.x_m[j], p.y_m[j])) continue;
          if (std::hypot(p.x_m[j] - p.x_m[i], p.y_m[j] - p.y_m[i]) <= reach)
            pairs.push_back({i, j});
        }
      }
  }
  return pairs;
}

nlohmann::json quartiles(std::vector<double> v) {
  if (v.empty()) return {{"count", 0}};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const double pos = q * double(v.size() - 1);
    const std::size_t k = std::size_t(pos);
    return k + 1 < v.size() ? v[k] + (pos - double(k)) * (v[k + 1] - v[k]) : v[k];
  };
  double sum = 0;
  for (double x : v) sum += x;
  return {{"count", v.size()}, {"median", at(0.5)}, {"mean", sum / double(v.size())},
          {"q25", at(0.25)},   {"q75", at(0.75)},   {"max", v.back()}};
}

nlohmann::json pair_gradient_statistics(const PointField& p, const std::vector<double>& s,
                                        const std::vector<std::array<std::size_t, 2>>& pairs) {
  std::vector<double> g;
  g.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    if (!std::isfinite(s[i]) || !std::isfinite(s[j])) continue;
    const double dist_um = std::hypot(p.x_m[j] - p.x_m[i], p.y_m[j] - p.y_m[i]) * 1e6;
    g.push_back(std::abs(s[j] - s[i]) / dist_um);
  }
  return quartiles(std::move(g));
}

}  // namespace cermet::compare
