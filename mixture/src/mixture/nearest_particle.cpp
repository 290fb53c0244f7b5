#include "cermet/mixture/nearest_particle.hpp"

#include <limits>

namespace cermet::mixture {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// 1D squared-distance transform d[p] = min_q ((p − q)² + f[q]) with the minimising q, by the
/// lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012, Algorithm 1). Periodic rows
/// add the sites shifted by ±n, so distances wrap around.
class Envelope1D {
 public:
  void run(const std::vector<double>& f, bool periodic, std::vector<double>& d,
           std::vector<int>& arg) {
    const int n = int(f.size());
    site_pos_.clear();
    site_f_.clear();
    site_q_.clear();
    for (int copy = periodic ? -1 : 0; copy <= (periodic ? 1 : 0); ++copy)
      for (int q = 0; q < n; ++q)
        if (f[q] < kInf) {
          site_pos_.push_back(double(q + copy * n));
          site_f_.push_back(f[q]);
          site_q_.push_back(q);
        }
    d.assign(n, kInf);
    arg.assign(n, -1);
    const int m = int(site_pos_.size());
    if (m == 0) return;
    v_.assign(m, 0);
    z_.assign(m + 1, 0.0);
    int k = 0;
    z_[0] = -kInf;
    z_[1] = kInf;
    for (int s = 1; s < m; ++s) {
      // Intersection with the rightmost parabola kept; z_[0] = −∞ ends the loop at k = 0.
      double sx = intersection(s, v_[k]);
      while (sx <= z_[k]) sx = intersection(s, v_[--k]);
      ++k;
      v_[k] = s;
      z_[k] = sx;
      z_[k + 1] = kInf;
    }
    k = 0;
    for (int p = 0; p < n; ++p) {
      while (z_[k + 1] < p) ++k;
      const int t = v_[k];
      const double dp = p - site_pos_[t];
      d[p] = dp * dp + site_f_[t];
      arg[p] = site_q_[t];
    }
  }

 private:
  double intersection(int s, int t) const {
    return ((site_f_[s] + site_pos_[s] * site_pos_[s]) -
            (site_f_[t] + site_pos_[t] * site_pos_[t])) /
           (2.0 * (site_pos_[s] - site_pos_[t]));
  }
  std::vector<double> site_pos_, site_f_;
  std::vector<int> site_q_, v_;
  std::vector<double> z_;
};

/// The two 1D passes (columns, then rows) with sites where `is_site(k)`; `nearest[k]` is the
/// index of a nearest site pixel (−1 when there is none).
template <class IsSite>
void transform(const PhaseMap& map, IsSite&& is_site, bool periodic,
               std::vector<double>& distance2_px, std::vector<long>& nearest) {
  const int nx = map.nx, ny = map.ny;
  distance2_px.assign(map.size(), kInf);
  nearest.assign(map.size(), -1);
  std::vector<double> column_d2(map.size());  // after the column pass, index(ix, iy)
  std::vector<int> column_arg(map.size());    // row of the nearest site in the column
  Envelope1D envelope;
  std::vector<double> f, d;
  std::vector<int> arg;

  f.resize(ny);
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) f[iy] = is_site(map.index(ix, iy)) ? 0.0 : kInf;
    envelope.run(f, periodic, d, arg);
    for (int iy = 0; iy < ny; ++iy) {
      column_d2[map.index(ix, iy)] = d[iy];
      column_arg[map.index(ix, iy)] = arg[iy];
    }
  }
  f.resize(nx);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) f[ix] = column_d2[map.index(ix, iy)];
    envelope.run(f, periodic, d, arg);
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = map.index(ix, iy);
      distance2_px[k] = d[ix];
      if (arg[ix] >= 0) nearest[k] = long(map.index(arg[ix], column_arg[map.index(arg[ix], iy)]));
    }
  }
}

}  // namespace

NearestParticleField nearest_particle_field(const PhaseMap& map, bool periodic) {
  NearestParticleField out;
  std::vector<long> nearest;
  transform(
      map, [&](std::size_t k) { return map.phase[k] == std::uint8_t(Phase::TiC); }, periodic,
      out.distance2_px, nearest);
  out.nearest_id.assign(map.size(), -1);
  for (std::size_t k = 0; k < map.size(); ++k)
    if (nearest[k] >= 0) out.nearest_id[k] = map.particle_id[std::size_t(nearest[k])];
  return out;
}

std::vector<double> distance2_to_matrix_px(const PhaseMap& map, bool periodic) {
  std::vector<double> distance2;
  std::vector<long> nearest;
  transform(
      map,
      [&](std::size_t k) {
        const auto p = Phase(map.phase[k]);
        return p == Phase::Binder || p == Phase::Transition;
      },
      periodic, distance2, nearest);
  return distance2;
}

}  // namespace cermet::mixture
