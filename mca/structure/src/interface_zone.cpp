#include "cermet/structure/interface_zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cermet/mixture/nearest_particle.hpp"

namespace cermet::structure {

using mixture::Phase;

double distance_from_surface_m(double distance2_px, double pixel_size_m) {
  return (std::sqrt(distance2_px) - 0.5) * pixel_size_m;
}

namespace {

/// ZonePlacement::Outward: the zone grows outward from the original surface (the maps made
/// before dissolution existed, unchanged bit for bit).
InterfaceReport grow_outward(mixture::PhaseMap& map, const mixture::TransitionProfile& profile,
                             bool periodic) {
  InterfaceReport report;
  const mixture::NearestParticleField near = mixture::nearest_particle_field(map, periodic);
  double sum_c = 0;
  for (std::size_t k = 0; k < map.size(); ++k) {
    if (map.phase[k] != std::uint8_t(Phase::Binder) || near.nearest_id[k] < 0) continue;
    const double c =
        profile.tic_fraction(distance_from_surface_m(near.distance2_px[k], map.pixel_size_m));
    if (!(c > 0)) continue;
    map.phase[k] = std::uint8_t(Phase::Transition);
    map.tic_fraction[k] = float(c);
    map.particle_id[k] = near.nearest_id[k];
    ++report.transition_pixels;
    sum_c += c;
  }
  report.transition_tic_area_fraction = sum_c / double(map.size());
  return report;
}

/// A pixel a particle's zone may change: its signed distance σ from the original surface
/// (σ < 0 inside the particle, where c was 1; σ > 0 in the binder, where c was 0).
struct ZonePixel {
  std::size_t k;
  double sigma_m;
};

/// The TiC a particle's pixels gain when its zone starts at depth a below the original surface:
/// G(a) = Σ_binder c(σ + a) − Σ_inside (1 − c(σ + a)) (docs/theory/graded-zones.md §2, eq. 3).
/// G falls monotonically (c is non-increasing in s) and continuously (c(0) = 1, c(w) = 0) in a.
double tic_gain(const std::vector<ZonePixel>& pixels, const mixture::TransitionProfile& profile,
                double depth_m) {
  double gain = 0;
  for (const ZonePixel& p : pixels) {
    const double c = profile.tic_fraction(p.sigma_m + depth_m);
    gain += p.sigma_m > 0 ? c : c - 1.0;
  }
  return gain;
}

/// The depth a in [0, w] with G(a) = 0 (§3): G(0) ≥ 0 (nothing inside changes) and G(w) ≤ 0
/// (nothing outside gains), so bisection brackets the root; it stops when the bracket is below
/// 1e-12 w (G is then zero to ~1e-9 of a pixel). Where G vanishes on an interval (a particle
/// without binder around it) the shallowest root is taken: the zone reaches in no further than
/// conservation needs.
double conserving_depth_m(const std::vector<ZonePixel>& pixels,
                          const mixture::TransitionProfile& profile) {
  const double w = profile.width_m();
  if (!(tic_gain(pixels, profile, 0.0) > 0)) return 0.0;
  double lo = 0.0, hi = w;  // G(lo) > 0 ≥ G(hi)
  for (int it = 0; it < 200 && hi - lo > 1e-12 * w; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tic_gain(pixels, profile, mid) > 0 ? lo : hi) = mid;
  }
  return hi;
}

/// ZonePlacement::Dissolution: TiC conserved per particle.
InterfaceReport dissolve_into_zones(mixture::PhaseMap& map,
                                    const mixture::TransitionProfile& profile, bool periodic) {
  InterfaceReport report;
  const double h = map.pixel_size_m, w = profile.width_m();
  const mixture::NearestParticleField near = mixture::nearest_particle_field(map, periodic);
  const std::vector<double> depth2 = mixture::distance2_to_matrix_px(map, periodic);

  // 1. Each particle's candidate pixels: its own mesoparticle pixels less than w deep, and the
  // binder pixels less than w out whose nearest original surface is its own.
  std::vector<std::vector<ZonePixel>> pixels;
  for (std::size_t k = 0; k < map.size(); ++k) {
    const Phase phase = Phase(map.phase[k]);
    std::int32_t id = -1;
    double sigma = 0;
    if (phase == Phase::TiC && map.particle_id[k] >= 0 && std::isfinite(depth2[k])) {
      id = map.particle_id[k];
      sigma = -distance_from_surface_m(depth2[k], h);
      if (!(sigma > -w)) continue;
    } else if (phase == Phase::Binder && near.nearest_id[k] >= 0) {
      id = near.nearest_id[k];
      sigma = distance_from_surface_m(near.distance2_px[k], h);
      if (!(sigma < w)) continue;
    } else {
      continue;
    }
    if (std::size_t(id) >= pixels.size()) pixels.resize(std::size_t(id) + 1);
    pixels[std::size_t(id)].push_back({k, sigma});
  }

  // 2. Per particle: the conserving depth, then the zone drawn at it.
  double sum_c = 0, fraction_sum = 0;
  report.inner_fraction_min = std::numeric_limits<double>::infinity();
  report.inner_fraction_max = 0;
  report.zone_depth_m.assign(pixels.size(), 0.0);
  for (std::size_t id = 0; id < pixels.size(); ++id) {
    const std::vector<ZonePixel>& own = pixels[id];
    if (own.empty()) continue;
    const double depth_m = conserving_depth_m(own, profile);
    double imbalance = 0;
    std::size_t changed = 0;
    for (const ZonePixel& p : own) {
      // Classified by the stored value, so that no transition pixel carries c = 1 exactly.
      const float c = float(profile.tic_fraction(p.sigma_m + depth_m));
      const bool inside = p.sigma_m < 0;
      if (inside ? !(c < 1.0f) : !(c > 0.0f)) continue;  // core stays TiC, far binder binder
      map.phase[p.k] = std::uint8_t(Phase::Transition);
      map.tic_fraction[p.k] = c;
      map.particle_id[p.k] = std::int32_t(id);
      imbalance += double(map.tic_fraction[p.k]) - (inside ? 1.0 : 0.0);
      sum_c += double(map.tic_fraction[p.k]);
      ++report.transition_pixels;
      ++changed;
    }
    if (!changed) continue;
    report.zone_depth_m[id] = depth_m;
    ++report.zoned_particles;
    const double fraction = depth_m / w;
    fraction_sum += fraction;
    report.inner_fraction_min = std::min(report.inner_fraction_min, fraction);
    report.inner_fraction_max = std::max(report.inner_fraction_max, fraction);
    report.largest_imbalance_px = std::max(report.largest_imbalance_px, std::abs(imbalance));
  }
  if (report.zoned_particles)
    report.inner_fraction_mean = fraction_sum / double(report.zoned_particles);
  else
    report.inner_fraction_min = 0;
  report.transition_tic_area_fraction = sum_c / double(map.size());
  return report;
}

}  // namespace

InterfaceReport apply_wide_interface(mixture::PhaseMap& map,
                                     const mixture::TransitionProfile& profile, bool periodic,
                                     ZonePlacement placement) {
  InterfaceReport report = placement == ZonePlacement::Dissolution
                               ? dissolve_into_zones(map, profile, periodic)
                               : grow_outward(map, profile, periodic);
  report.placement = placement;
  return report;
}

}  // namespace cermet::structure
