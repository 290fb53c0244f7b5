#include "cermet/mixture/interface_gradient.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <stdexcept>

#include "cermet/io/output_file.hpp"
#include "cermet/mixture/nearest_particle.hpp"

namespace cermet::mixture {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The four pixel edges: towards +x, −x, +y, −y.
constexpr std::array<std::array<int, 2>, 4> kEdgeDirections = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

/// Quartile summary; count 0 when empty.
nlohmann::json quartiles(std::vector<double> v) {
  if (v.empty()) return {{"count", 0}};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const double pos = q * double(v.size() - 1);
    const std::size_t k = std::size_t(pos);
    return k + 1 < v.size() ? v[k] + (pos - double(k)) * (v[k + 1] - v[k]) : v[k];
  };
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  return {{"count", v.size()}, {"median", at(0.5)}, {"mean", mean},
          {"q25", at(0.25)},   {"q75", at(0.75)},   {"max", v.back()}};
}

/// Points binned in square cells of side `cell` over their bounding box.
class PointBins {
 public:
  PointBins(const std::vector<double>& x, const std::vector<double>& y, double cell)
      : x_(x), y_(y), cell_(cell) {
    if (x.empty()) return;
    x0_ = *std::min_element(x.begin(), x.end());
    y0_ = *std::min_element(y.begin(), y.end());
    nx_ = int(std::floor((*std::max_element(x.begin(), x.end()) - x0_) / cell)) + 1;
    ny_ = int(std::floor((*std::max_element(y.begin(), y.end()) - y0_) / cell)) + 1;
    start_.assign(std::size_t(nx_) * ny_ + 1, 0);
    for (std::size_t k = 0; k < x.size(); ++k) ++start_[bin(x[k], y[k]) + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(x.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < x.size(); ++k) items_[fill[bin(x[k], y[k])]++] = std::uint32_t(k);
  }
  /// Calls f(k) for every point within `reach` (≤ cell) of (x, y), in index order per cell.
  template <class F>
  void near(double x, double y, double reach, F&& f) const {
    if (items_.empty()) return;
    const int bx = int(std::floor((x - x0_) / cell_)), by = int(std::floor((y - y0_) / cell_));
    for (int j = std::max(0, by - 1); j <= std::min(ny_ - 1, by + 1); ++j)
      for (int i = std::max(0, bx - 1); i <= std::min(nx_ - 1, bx + 1); ++i) {
        const std::size_t b = std::size_t(j) * nx_ + i;
        for (std::uint32_t s = start_[b]; s < start_[b + 1]; ++s) {
          const std::uint32_t k = items_[s];
          if (std::hypot(x_[k] - x, y_[k] - y) <= reach) f(k);
        }
      }
  }

 private:
  std::size_t bin(double x, double y) const {
    const int i = std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
    const int j = std::clamp(int(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
    return std::size_t(j) * nx_ + i;
  }
  const std::vector<double>&x_, &y_;
  double cell_, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, items_;
};

}  // namespace

double GridField::at(double x, double y) const {
  if (nx < 2 || ny < 2) return kNaN;
  const double u = (x - x0_m) / spacing_m - 0.5, v = (y - y0_m) / spacing_m - 0.5;
  if (!(u >= 0 && v >= 0 && u <= nx - 1 && v <= ny - 1)) return kNaN;  // also NaN input
  const int i = std::min(int(u), nx - 2), j = std::min(int(v), ny - 2);
  const double t = u - i, w = v - j;
  // A corner without value makes the point valueless even at weight 0 (0 · NaN = NaN): the
  // field is not read across its own holes.
  return (1 - t) * (1 - w) * value[index(i, j)] + t * (1 - w) * value[index(i + 1, j)] +
         (1 - t) * w * value[index(i, j + 1)] + t * w * value[index(i + 1, j + 1)];
}

bool GradientRegion::contains(double x, double y) const {
  if (!(x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m)) return false;
  for (const auto& d : excluded)
    if (std::hypot(x - d.x_m, y - d.y_m) < d.radius_m) return false;
  return true;
}

nlohmann::json to_json(const GradientRegion& r) {
  const auto um = [](double v) { return std::isfinite(v) ? nlohmann::json(v * 1e6) : nullptr; };
  nlohmann::json discs = nlohmann::json::array();
  for (const auto& d : r.excluded)
    discs.push_back(
        {{"x_um", d.x_m * 1e6}, {"y_um", d.y_m * 1e6}, {"radius_um", d.radius_m * 1e6}});
  return {{"x_um", {um(r.x_min_m), um(r.x_max_m)}},
          {"y_um", {um(r.y_min_m), um(r.y_max_m)}},
          {"excluded_discs", discs}};
}

GridField pixel_centre_grid(const PhaseMap& map, const GradientRegion& r) {
  const double h = map.pixel_size_m;
  const auto first = [&](double lo, int n) {
    return std::isfinite(lo) ? std::clamp(int(std::floor(lo / h)), 0, n - 1) : 0;
  };
  const auto last = [&](double hi, int n) {
    return std::isfinite(hi) ? std::clamp(int(std::floor(hi / h)), 0, n - 1) : n - 1;
  };
  const int i0 = first(r.x_min_m, map.nx), i1 = last(r.x_max_m, map.nx);
  const int j0 = first(r.y_min_m, map.ny), j1 = last(r.y_max_m, map.ny);
  GridField g;
  g.spacing_m = h;
  g.x0_m = i0 * h;
  g.y0_m = j0 * h;
  g.nx = std::max(0, i1 - i0 + 1);
  g.ny = std::max(0, j1 - j0 + 1);
  return g;
}

GridField grid_field_from_points(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& value, double reach,
                                 double resolution_m, GridField grid) {
  if (x.size() != y.size() || x.size() != value.size())
    throw std::invalid_argument("grid_field_from_points: coordinate and value counts differ");
  if (!(reach > 0)) throw std::invalid_argument("grid_field_from_points: neighbour distance <= 0");
  const std::size_t n = x.size();
  const PointBins bins(x, y, reach);

  // Each point's fan: its neighbours by angle; consecutive ones that neighbour each other and
  // turn by less than π span a triangle with it.
  std::vector<std::uint32_t> fan_start(n + 1, 0);
  std::vector<std::array<std::uint32_t, 2>> fans;
  std::vector<std::pair<double, std::uint32_t>> around;
  for (std::size_t i = 0; i < n; ++i) {
    around.clear();
    bins.near(x[i], y[i], reach, [&](std::uint32_t k) {
      if (k != i) around.emplace_back(std::atan2(y[k] - y[i], x[k] - x[i]), k);
    });
    std::sort(around.begin(), around.end());
    const std::size_t m = around.size();
    for (std::size_t a = 0; m >= 2 && a < m; ++a) {
      const auto& [ta, ka] = around[a];
      const auto& [tb, kb] = around[(a + 1) % m];
      double turn = tb - ta;
      if (turn <= 0) turn += 2 * M_PI;
      if (turn < M_PI && std::hypot(x[kb] - x[ka], y[kb] - y[ka]) <= reach)
        fans.push_back({ka, kb});
    }
    fan_start[i + 1] = std::uint32_t(fans.size());
  }

  grid.value.assign(grid.size(), kNaN);
  grid.resolution_m = resolution_m;
  std::vector<std::pair<double, std::uint32_t>> candidates;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double px = grid.x(i), py = grid.y(j);
      candidates.clear();
      bins.near(px, py, reach, [&](std::uint32_t k) {
        candidates.emplace_back(std::hypot(x[k] - px, y[k] - py), k);
      });
      std::sort(candidates.begin(), candidates.end());
      double found = kNaN;
      for (const auto& [dist, a] : candidates) {
        for (std::uint32_t f = fan_start[a]; f < fan_start[a + 1]; ++f) {
          const std::uint32_t b = fans[f][0], c = fans[f][1];
          const double x1 = x[b] - x[a], y1 = y[b] - y[a], x2 = x[c] - x[a], y2 = y[c] - y[a];
          const double det = x1 * y2 - x2 * y1;
          const double qx = px - x[a], qy = py - y[a];
          const double lb = (qx * y2 - x2 * qy) / det, lc = (x1 * qy - qx * y1) / det;
          const double la = 1 - lb - lc;
          constexpr double eps = -1e-9;  // a node on a shared edge belongs to both triangles
          if (la < eps || lb < eps || lc < eps) continue;
          const double v = la * value[a] + lb * value[b] + lc * value[c];
          if (std::isfinite(v)) {
            found = v;
            break;
          }
        }
        if (std::isfinite(found)) break;
      }
      grid.value[grid.index(i, j)] = found;
    }
  return grid;
}

InterfaceGradientResult interface_gradient(const PhaseMap& map, const GridField& field,
                                           const InterfaceGradientSettings& s,
                                           const GradientRegion& region) {
  const double h = s.length_scale_m;
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("interface gradient: the derivative length is not positive");
  if (h < field.resolution_m * (1 - 1e-9))
    throw std::invalid_argument("interface gradient: derivative length " + std::to_string(h * 1e6) +
                                " um below the field's resolution " +
                                std::to_string(field.resolution_m * 1e6) + " um");
  if (!(s.inside_m >= 0 && s.outside_m >= 0 && s.zone_width_m >= 0) || s.steps_per_length < 2 ||
      s.steps_per_length % 2 != 0 || !(field.spacing_m > 0))
    throw std::invalid_argument("interface gradient: invalid path settings");

  InterfaceGradientResult out;
  out.settings = s;
  out.region = region;
  out.field_resolution_m = field.resolution_m;
  const double px = map.pixel_size_m;
  const int m = s.steps_per_length, half = m / 2;
  const double step = h / m;
  const double sigma_n = s.normal_smoothing_m > 0 ? s.normal_smoothing_m : 3.0 * px;
  out.step_m = step;
  out.normal_smoothing_m = sigma_n;
  const double s0 = -s.inside_m, s1 = s.zone_width_m + s.outside_m;
  const int K = int(std::floor((s1 - s0) / step + 1e-9));  // samples 0..K

  const NearestParticleField near = nearest_particle_field(map, /*periodic=*/false);
  const auto core = [&](int i, int j) { return map.phase_at(i, j) == Phase::TiC; };
  const int reach_px = int(std::ceil(3.0 * sigma_n / px));
  std::vector<double> sigma(std::size_t(K) + 1);

  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix) {
      if (!core(ix, iy)) continue;
      const std::int32_t id = map.particle_id[map.index(ix, iy)];
      if (id < 0) continue;
      for (const auto& [dx, dy] : kEdgeDirections) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= map.nx || jy >= map.ny || core(jx, jy)) continue;
        GradientPath p;
        p.particle = id;
        p.x_m = (ix + 0.5 + 0.5 * dx) * px;
        p.y_m = (iy + 0.5 + 0.5 * dy) * px;
        if (!region.contains(p.x_m, p.y_m)) continue;
        ++out.anchors;
        // Outward normal: minus the gradient of the Gaussian-smoothed indicator of this
        // particle's c = 1 pixels, ∝ Σ w_q (x − x_q) (§2.2); the pixel edge's own normal if the
        // sum vanishes.
        double vx = 0, vy = 0;
        for (int qy = std::max(0, iy - reach_px); qy <= std::min(map.ny - 1, iy + reach_px); ++qy)
          for (int qx = std::max(0, ix - reach_px); qx <= std::min(map.nx - 1, ix + reach_px);
               ++qx) {
            const std::size_t q = map.index(qx, qy);
            if (!core(qx, qy) || map.particle_id[q] != id) continue;
            const double ex = p.x_m - map.x_centre(qx), ey = p.y_m - map.y_centre(qy);
            const double w = std::exp(-(ex * ex + ey * ey) / (2 * sigma_n * sigma_n));
            vx += w * ex;
            vy += w * ey;
          }
        const double norm = std::hypot(vx, vy);
        p.nx = norm > 0 ? vx / norm : dx;
        p.ny = norm > 0 ? vy / norm : dy;

        // Walk; the first point that fails ends the path.
        int valid = 0;
        for (int k = 0; k <= K; ++k) {
          const double sk = s0 + k * step;
          const double x = p.x_m + sk * p.nx, y = p.y_m + sk * p.ny;
          if (!(x >= 0 && y >= 0 && x < map.width_m() && y < map.height_m())) break;
          if (!region.contains(x, y)) break;
          if (near.nearest_id[map.index_at_point(x, y)] != id) break;
          const double v = field.at(x, y);
          if (!std::isfinite(v)) break;
          sigma[std::size_t(k)] = v;
          valid = k + 1;
          if (map.phase[map.index_at_point(x, y)] == std::uint8_t(Phase::Binder))
            p.reaches_binder = true;
        }
        if (valid < m + 1) {
          ++out.dropped;
          continue;
        }
        double max = 0, sum = 0;
        int count = 0;
        for (int c = half; c + half < valid; ++c) {
          const double d =
              std::abs(sigma[std::size_t(c + half)] - sigma[std::size_t(c - half)]) / h;
          max = std::max(max, d);
          sum += d;
          ++count;
        }
        p.max_Pa_per_m = max;
        p.mean_Pa_per_m = sum / count;
        p.length_m = (valid - 1) * step;
        p.full_length = valid == K + 1;
        if (p.full_length) {
          const double sk = s0 + K * step;
          const std::size_t e = map.index_at_point(p.x_m + sk * p.nx, p.y_m + sk * p.ny);
          p.ends_in_zone = map.phase[e] == std::uint8_t(Phase::Transition);
        }
        out.paths.push_back(p);
      }
    }
  return out;
}

nlohmann::json to_json(const InterfaceGradientResult& r) {
  std::vector<double> maxima, means;
  std::size_t cut = 0, in_zone = 0, binder = 0;
  for (const auto& p : r.paths) {
    maxima.push_back(p.max_Pa_per_m * 1e-12);
    means.push_back(p.mean_Pa_per_m * 1e-12);
    cut += p.full_length ? 0 : 1;
    in_zone += p.ends_in_zone ? 1 : 0;
    binder += p.reaches_binder ? 1 : 0;
  }
  nlohmann::json mean_stats = quartiles(means);
  const auto& s = r.settings;
  return {{"definition",
           "paths along the outward normal of every particle's c = 1 surface, s from -inside to "
           "zone_width + outside; D_h(s) = [sigma_int(s + h/2) - sigma_int(s - h/2)] / h; per path "
           "the largest and the mean |D_h|; MPa/um (docs/theory/interface-gradient.md)"},
          {"length_scale_um", s.length_scale_m * 1e6},
          {"field_resolution_um", r.field_resolution_m * 1e6},
          {"path_um", {-s.inside_m * 1e6, (s.zone_width_m + s.outside_m) * 1e6}},
          {"zone_width_um", s.zone_width_m * 1e6},
          {"step_um", r.step_m * 1e6},
          {"normal_smoothing_um", r.normal_smoothing_m * 1e6},
          {"region", to_json(r.region)},
          {"anchors", r.anchors},
          {"paths", r.paths.size()},
          {"dropped_shorter_than_h", r.dropped},
          {"paths_cut_short", cut},
          {"paths_ending_in_zone", in_zone},
          {"paths_reaching_binder", binder},
          {"path_max_MPa_per_um", quartiles(maxima)},
          {"path_mean_MPa_per_um", mean_stats}};
}

void write_gradient_paths_csv(const std::filesystem::path& file, const InterfaceGradientResult& r) {
  std::ofstream out(file);
  out << std::setprecision(8);
  out << "# interface-gradient paths (docs/theory/interface-gradient.md): h = "
      << r.settings.length_scale_m * 1e6 << " um, s from " << -r.settings.inside_m * 1e6 << " to "
      << (r.settings.zone_width_m + r.settings.outside_m) * 1e6 << " um\n";
  out << "x_um,y_um,normal_x,normal_y,particle_id,length_um,max_MPa_per_um,mean_MPa_per_um,"
         "full_length,ends_in_zone,reaches_binder\n";
  for (const auto& p : r.paths)
    out << p.x_m * 1e6 << ',' << p.y_m * 1e6 << ',' << p.nx << ',' << p.ny << ',' << p.particle
        << ',' << p.length_m * 1e6 << ',' << p.max_Pa_per_m * 1e-12 << ','
        << p.mean_Pa_per_m * 1e-12 << ',' << (p.full_length ? 1 : 0) << ','
        << (p.ends_in_zone ? 1 : 0) << ',' << (p.reaches_binder ? 1 : 0) << '\n';
  io::check_written(out, file);  // after the last line: a full disk fails here, not at the open
}

}  // namespace cermet::mixture
