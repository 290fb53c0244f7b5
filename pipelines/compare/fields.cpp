#include "compare/fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cermet::compare {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Sources farther than this many smoothing lengths weigh less than e^(−4.5) ≈ 1 %.
constexpr double kKernelReach = 3.0;

/// Sources binned into square cells of side `cell_m`, so that a grid point visits only the
/// sources of the cells its kernel reaches.
class Bins {
 public:
  Bins(const PointField& f, double cell_m) : cell_(cell_m) {
    for (std::size_t k = 0; k < f.size(); ++k) {
      xmin_ = std::min(xmin_, f.x_m[k]);
      ymin_ = std::min(ymin_, f.y_m[k]);
      xmax_ = std::max(xmax_, f.x_m[k]);
      ymax_ = std::max(ymax_, f.y_m[k]);
    }
    nx_ = f.size() ? int((xmax_ - xmin_) / cell_) + 1 : 0;
    ny_ = f.size() ? int((ymax_ - ymin_) / cell_) + 1 : 0;
    start_.assign(std::size_t(nx_) * ny_ + 1, 0);
    std::vector<std::size_t> cell_of(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      cell_of[k] = cell(f.x_m[k], f.y_m[k]);
      ++start_[cell_of[k] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(f.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < f.size(); ++k) items_[fill[cell_of[k]]++] = k;
  }

  /// Calls f(k) for every source in the cells within `reach` of (x, y).
  template <class F>
  void visit(double x, double y, double reach, F&& f) const {
    if (nx_ == 0) return;
    const int i0 = std::max(0, int(std::floor((x - reach - xmin_) / cell_)));
    const int i1 = std::min(nx_ - 1, int(std::floor((x + reach - xmin_) / cell_)));
    const int j0 = std::max(0, int(std::floor((y - reach - ymin_) / cell_)));
    const int j1 = std::min(ny_ - 1, int(std::floor((y + reach - ymin_) / cell_)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = std::size_t(j) * nx_ + i;
        for (std::size_t s = start_[c]; s < start_[c + 1]; ++s) f(items_[s]);
      }
  }

 private:
  std::size_t cell(double x, double y) const {
    const int i = std::min(nx_ - 1, int((x - xmin_) / cell_));
    const int j = std::min(ny_ - 1, int((y - ymin_) / cell_));
    return std::size_t(j) * nx_ + i;
  }
  double cell_;
  double xmin_ = 1e300, ymin_ = 1e300, xmax_ = -1e300, ymax_ = -1e300;
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, items_;
};

}  // namespace

Grid specimen_grid(double width_m, double height_m, double spacing_m) {
  Grid g;
  g.nx = std::max(1, int(std::lround(width_m / spacing_m)));
  g.ny = std::max(1, int(std::lround(height_m / spacing_m)));
  // One spacing for both directions; the short side decides it so that the rows fill the height
  // (the bending stress peaks at the faces), the columns then overhang the width by < h/2.
  g.spacing_m = height_m / g.ny;
  g.nx = std::max(1, int(std::lround(width_m / g.spacing_m)));
  g.x0_m = 0.5 * (width_m - g.nx * g.spacing_m);
  g.y0_m = 0;
  return g;
}

std::vector<double> smooth_onto_grid(const PointField& f, const Grid& g, double length_m) {
  std::vector<double> out(g.size(), kNaN);
  const double reach = kKernelReach * length_m;
  const Bins bins(f, reach);
  const double inv_two_l2 = 1.0 / (2.0 * length_m * length_m);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i), y = g.y(j);
      double sw = 0, swv = 0;
      bins.visit(x, y, reach, [&](std::size_t k) {
        if (!std::isfinite(f.value[k])) return;
        const double r2 = (f.x_m[k] - x) * (f.x_m[k] - x) + (f.y_m[k] - y) * (f.y_m[k] - y);
        if (r2 > reach * reach) return;
        const double w = std::exp(-r2 * inv_two_l2);
        sw += w;
        swv += w * f.value[k];
      });
      if (sw > 0) out[g.index(i, j)] = swv / sw;
    }
  return out;
}

std::pair<double, std::string> Region::nearest_cylinder(double x, double y) const {
  double best = std::numeric_limits<double>::infinity();
  std::string name;
  for (const auto& c : cylinders) {
    const double d = std::hypot(x - c.x_m, y - c.y_m) - c.radius_m;
    if (d < best) best = d, name = c.name;
  }
  return {best, name};
}

bool Region::contains(double x, double y) const {
  if (x < 0 || x > width_m || y < 0 || y > height_m) return false;
  return nearest_cylinder(x, y).first >= clearance_m;
}

std::vector<std::uint8_t> region_mask(const Grid& g, const Region& region) {
  std::vector<std::uint8_t> m(g.size(), 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) m[g.index(i, j)] = region.contains(g.x(i), g.y(j)) ? 1 : 0;
  return m;
}

FieldDifference compare_on_grid(const Grid& g, const std::vector<double>& a,
                                const std::vector<double>& b, const std::vector<std::uint8_t>& mask,
                                std::size_t extremes, double separation_m) {
  FieldDifference d;
  std::vector<std::size_t> used;
  double sa = 0, sb = 0;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (mask[k] && std::isfinite(a[k]) && std::isfinite(b[k])) {
      used.push_back(k);
      sa += a[k];
      sb += b[k];
    }
  d.points = used.size();
  if (used.empty()) return d;
  const double n = double(used.size());
  d.mean_a = sa / n;
  d.mean_b = sb / n;
  double saa = 0, sbb = 0, sab = 0, diff2 = 0, b2 = 0;
  d.max_a = d.max_b = -std::numeric_limits<double>::infinity();
  for (std::size_t k : used) {
    const double da = a[k] - d.mean_a, db = b[k] - d.mean_b;
    saa += da * da;
    sbb += db * db;
    sab += da * db;
    diff2 += (a[k] - b[k]) * (a[k] - b[k]);
    b2 += b[k] * b[k];
    d.max_a = std::max(d.max_a, a[k]);
    d.max_b = std::max(d.max_b, b[k]);
    d.max_abs_difference = std::max(d.max_abs_difference, std::abs(a[k] - b[k]));
  }
  d.relative_l2 = b2 > 0 ? std::sqrt(diff2 / b2) : 0.0;
  d.pearson = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
  d.rms_difference = std::sqrt(diff2 / n);

  std::sort(used.begin(), used.end(), [&](std::size_t p, std::size_t q) {
    return std::abs(a[p] - b[p]) > std::abs(a[q] - b[q]);
  });
  for (std::size_t k : used) {
    if (d.largest.size() >= extremes) break;
    const int i = int(k % std::size_t(g.nx)), j = int(k / std::size_t(g.nx));
    const double x = g.x(i), y = g.y(j);
    const bool distinct = std::all_of(d.largest.begin(), d.largest.end(), [&](const auto& e) {
      return std::hypot(e.x_m - x, e.y_m - y) >= separation_m;
    });
    if (distinct) d.largest.push_back({x, y, a[k], b[k]});
  }
  return d;
}

nlohmann::json to_json(const FieldDifference& d, const std::string& a_name,
                       const std::string& b_name, const Region& region) {
  nlohmann::json largest = nlohmann::json::array();
  for (const auto& e : d.largest) {
    const auto [dist, name] = region.nearest_cylinder(e.x_m, e.y_m);
    largest.push_back({{"x_um", e.x_m * 1e6},
                       {"y_um", e.y_m * 1e6},
                       {a_name + "_MPa", e.a},
                       {b_name + "_MPa", e.b},
                       {"difference_MPa", e.a - e.b},
                       {"nearest_cylinder", name},
                       {"distance_to_cylinder_um", dist * 1e6}});
  }
  return {{"points", d.points},
          {"relative_l2", d.relative_l2},
          {"pearson", d.pearson},
          {"mean_" + a_name + "_MPa", d.mean_a},
          {"mean_" + b_name + "_MPa", d.mean_b},
          {"max_" + a_name + "_MPa", d.max_a},
          {"max_" + b_name + "_MPa", d.max_b},
          {"rms_difference_MPa", d.rms_difference},
          {"max_abs_difference_MPa", d.max_abs_difference},
          {"largest_differences", largest}};
}

}  // namespace cermet::compare
