// How a wide zone forms (interface.zone_placement; docs/theory/graded-zones.md):
//  - outward is the rule as it was before dissolution existed, array for array;
//  - dissolution conserves TiC particle by particle (seeds, widths, profiles, secondaries,
//    periodic wrap, map edges, zones that meet);
//  - the conserving depth against closed forms: a flat surface (a = ∫c ds, exact for the linear
//    profile on the pixel grid) and a disc (a quadratic in a), pixel by pixel against a
//    brute-force distance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cermet/mixture/nearest_particle.hpp"
#include "cermet/structure/generator.hpp"
#include "cermet/structure/interface_zone.hpp"
#include "structure_fixtures.hpp"

using namespace cermet::structure;
using cermet::mixture::Phase;
using cermet::mixture::PhaseMap;
using cermet::mixture::TransitionProfile;
namespace t = cermet::structure::testing;

namespace {

constexpr double kH = 0.1e-6;

/// Conservation tolerance, pixels of c per particle: c is stored as float32 (rounding ≤ 2^-24 ≈
/// 6e-8 relative) over at most a few thousand changed pixels of one particle (≤ 3e-4 px), and the
/// depth is found to 1e-12 w. The rule's own requirement is one pixel; this is 1000 times tighter,
/// so a rule that was off by a pixel row on one particle fails.
constexpr double kConservedPx = 1e-3;

StructureParameters scene(std::uint64_t seed, const TransitionProfile& profile,
                          ZonePlacement placement, bool modified_layer = false) {
  StructureParameters p = t::small_scene(0.5, seed);
  p.interface.kind = InterfaceKind::Wide;
  p.interface.profile = profile;
  p.interface.zone_placement = placement;
  p.modified_layer.enabled = modified_layer;
  return p;
}

/// The same scene without zones: the map the zone step starts from.
PhaseMap before_zones(StructureParameters p) {
  p.interface.kind = InterfaceKind::Narrow;
  return generate_structure(p).map;
}

/// Σ c of each particle's own pixels (mesoparticle and transition pixels carrying its id; the
/// secondaries keep c = 1 and are left out on both sides), from the map's arrays alone.
std::vector<double> tic_by_particle(const PhaseMap& m) {
  std::vector<double> sum;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const Phase phase = Phase(m.phase[k]);
    if ((phase != Phase::TiC && phase != Phase::Transition) || m.particle_id[k] < 0) continue;
    const auto id = std::size_t(m.particle_id[k]);
    if (id >= sum.size()) sum.resize(id + 1, 0.0);
    sum[id] += double(m.tic_fraction[k]);
  }
  return sum;
}

/// Largest |Σ c after − Σ c before| over the particles, in pixels.
double largest_imbalance_px(const PhaseMap& before, const PhaseMap& after) {
  std::vector<double> a = tic_by_particle(after), b = tic_by_particle(before);
  a.resize(std::max(a.size(), b.size()), 0.0);
  b.resize(a.size(), 0.0);
  double worst = 0;
  for (std::size_t id = 0; id < a.size(); ++id) worst = std::max(worst, std::abs(a[id] - b[id]));
  return worst;
}

bool same_arrays(const PhaseMap& a, const PhaseMap& b) {
  return a.phase == b.phase && a.tic_fraction == b.tic_fraction &&
         a.nano_fraction == b.nano_fraction && a.particle_id == b.particle_id;
}

/// The outward rule exactly as interface_zone.cpp had it before dissolution existed (kept here as
/// the reference the outward placement must reproduce).
void outward_reference(PhaseMap& map, const TransitionProfile& profile, bool periodic) {
  const auto near = cermet::mixture::nearest_particle_field(map, periodic);
  for (std::size_t k = 0; k < map.size(); ++k) {
    if (map.phase[k] != std::uint8_t(Phase::Binder) || near.nearest_id[k] < 0) continue;
    const double c =
        profile.tic_fraction((std::sqrt(near.distance2_px[k]) - 0.5) * map.pixel_size_m);
    if (!(c > 0)) continue;
    map.phase[k] = std::uint8_t(Phase::Transition);
    map.tic_fraction[k] = float(c);
    map.particle_id[k] = near.nearest_id[k];
  }
}

/// A map with TiC where `inside(ix, iy)`, particle id 0.
template <class Inside>
PhaseMap drawn(int nx, int ny, double h, Inside&& inside) {
  PhaseMap m(nx, ny, h);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      if (inside(ix, iy)) {
        const std::size_t k = m.index(ix, iy);
        m.phase[k] = std::uint8_t(Phase::TiC);
        m.tic_fraction[k] = 1.0f;
        m.particle_id[k] = 0;
      }
  return m;
}

/// ∫_0^w c ds and ∫_0^w c s ds by the midpoint rule on 10^5 panels (error ~1e-10 w²).
std::pair<double, double> moments(const TransitionProfile& p) {
  const int n = 100000;
  const double ds = p.width_m() / n;
  double m0 = 0, m1 = 0;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) * ds, c = p.tic_fraction(s);
    m0 += c * ds;
    m1 += c * s * ds;
  }
  return {m0, m1};
}

}  // namespace

TEST(ZonePlacement, OutwardIsTheOriginalRuleArrayForArray) {
  // Against the unchanged algorithm on the same maps: seeds, both profile kinds, with and without
  // the modified layer's secondaries. Exact: the same arithmetic on the same pixels.
  for (std::uint64_t seed : {1, 2, 3})
    for (const auto& profile :
         {TransitionProfile::linear(0.8e-6), TransitionProfile::power_law(0.8e-6, 2.0)})
      for (bool layer : {false, true}) {
        const StructureParameters p = scene(seed, profile, ZonePlacement::Outward, layer);
        PhaseMap reference = before_zones(p);
        outward_reference(reference, profile, true);
        const GeneratedStructure g = generate_structure(p);
        EXPECT_TRUE(same_arrays(g.map, reference))
            << "seed " << seed << " " << profile.describe() << (layer ? " layer" : "");
        EXPECT_EQ(g.report.interface.placement, ZonePlacement::Outward);
      }
}

TEST(ZonePlacement, DissolutionConservesTiCPerParticle) {
  int cases = 0;
  for (std::uint64_t seed : {1, 2, 3})
    for (double w : {0.4e-6, 0.8e-6, 1.2e-6})
      for (const auto& profile :
           {TransitionProfile::linear(w), TransitionProfile::power_law(w, 2.0)}) {
        const StructureParameters p = scene(seed, profile, ZonePlacement::Dissolution);
        const PhaseMap before = before_zones(p);
        const GeneratedStructure g = generate_structure(p);
        const std::string what = "seed " + std::to_string(seed) + " " + profile.describe();
        EXPECT_LE(largest_imbalance_px(before, g.map), kConservedPx) << what;
        // The generator's own bookkeeping says the same (it sums the same stored floats).
        EXPECT_LE(g.report.interface.largest_imbalance_px, kConservedPx) << what;
        // The whole map: Σc unchanged to float summation over ~6e4 pixels (1e-6 of the area).
        EXPECT_NEAR(g.map.tic_area_fraction(), before.tic_area_fraction(), 1e-6) << what;
        // The zone really reaches inside: some particle pixels became transition.
        EXPECT_LT(t::count_phase(g.map, Phase::TiC), t::count_phase(before, Phase::TiC)) << what;
        EXPECT_EQ(g.report.interface.placement, ZonePlacement::Dissolution) << what;
        ++cases;
      }
  EXPECT_EQ(cases, 18);
}

TEST(ZonePlacement, SecondariesStayAndTheParentsStillConserve) {
  const TransitionProfile profile = TransitionProfile::linear(0.8e-6);
  const StructureParameters p =
      scene(1, profile, ZonePlacement::Dissolution, /*modified_layer=*/true);
  const PhaseMap before = before_zones(p);
  const GeneratedStructure g = generate_structure(p);
  ASSERT_GT(t::count_phase(before, Phase::TiCSecondary), 0u);
  // Secondary pixels are neither sources nor targets of a zone: exactly the same pixels, c = 1.
  for (std::size_t k = 0; k < before.size(); ++k)
    if (before.phase[k] == std::uint8_t(Phase::TiCSecondary)) {
      ASSERT_EQ(g.map.phase[k], std::uint8_t(Phase::TiCSecondary)) << k;
      ASSERT_EQ(g.map.tic_fraction[k], 1.0f) << k;
    }
  EXPECT_LE(largest_imbalance_px(before, g.map), kConservedPx);  // reason at kConservedPx
}

TEST(ZonePlacement, FlatSurfaceZoneStartsAtTheProfileIntegral) {
  // A slab 30 pixels thick, periodic both ways: two flat faces. Mass balance per unit length of
  // face: the particle loses a, the zone holds ∫_0^w c ds from its inner edge, so a = ∫c ds
  // (= w/2 linear, w/3 for (1 - s/w)²).
  const int nx = 40, ny = 80;
  PhaseMap slab = drawn(nx, ny, kH, [](int, int iy) { return iy >= 25 && iy < 55; });
  const TransitionProfile linear = TransitionProfile::linear(0.8e-6);
  PhaseMap a = slab;
  const InterfaceReport r = apply_wide_interface(a, linear, true, ZonePlacement::Dissolution);
  // Linear at w = 8 h: the pixel centres sit symmetrically about the face at depth w/2, so the
  // balance is exact on the grid: a = w/2 to the bisection's 1e-12 w (1e-9 of the width here).
  EXPECT_NEAR(r.zone_depth_m[0] / 0.8e-6, 0.5, 1e-9);
  EXPECT_LE(largest_imbalance_px(slab, a), kConservedPx);

  const TransitionProfile power = TransitionProfile::power_law(0.8e-6, 2.0);
  PhaseMap b = slab;
  const InterfaceReport q = apply_wide_interface(b, power, true, ZonePlacement::Dissolution);
  // Power law: the pixel rows sample c at their centres (midpoint rule). Its error on each side's
  // sum is ~(h²/24)·|Δc'| with |Δc'| ≤ 2/w, i.e. a shift of a by ≲ h²/(12 w) ≈ 1e-3 w here
  // (measured 4e-4 w): tolerance 2e-3 of w, far below the linear-vs-power difference (w/6).
  EXPECT_NEAR(q.zone_depth_m[0] / 0.8e-6, 1.0 / 3.0, 2e-3);
  EXPECT_LE(largest_imbalance_px(slab, b), kConservedPx);
}

TEST(ZonePlacement, DiscZoneAgainstTheClosedFormPixelByPixel) {
  // One disc of radius R = 1.5 μm at h = 0.05 μm, non-periodic. Mass balance on a circle (zone
  // from r = R - a outward, c(u) with u = r - (R - a)):
  //   ∫_0^w c(u) (R - a + u) du = ∫_0^a (R - a + u) du  ⇒  a²/2 - (R + m0) a + R m0 + m1 = 0,
  //   a = R + m0 - sqrt((R + m0)² - 2 (R m0 + m1)),   m0 = ∫c du, m1 = ∫c u du
  // (convexity: a ≈ m0 + (m1 - m0²/2)/R, deeper than on a flat face).
  const double h = 0.05e-6, radius = 1.5e-6;
  const int n = 120;
  const double xc = 0.5 * n * h;
  PhaseMap disc = drawn(n, n, h, [&](int ix, int iy) {
    const double dx = (ix + 0.5) * h - xc, dy = (iy + 0.5) * h - xc;
    return dx * dx + dy * dy <= radius * radius;
  });
  std::size_t tic_pixels = t::count_phase(disc, Phase::TiC);
  // The pixel disc's equivalent radius, so that the closed form balances the same area.
  const double r_eq = std::sqrt(double(tic_pixels) * h * h / 3.14159265358979323846);
  for (const auto& profile :
       {TransitionProfile::linear(0.8e-6), TransitionProfile::power_law(0.8e-6, 2.0)}) {
    PhaseMap m = disc;
    const InterfaceReport r = apply_wide_interface(m, profile, false, ZonePlacement::Dissolution);
    const auto [m0, m1] = moments(profile);
    const double b = r_eq + m0;
    const double a_closed = b - std::sqrt(b * b - 2.0 * (r_eq * m0 + m1));
    // The pixel disc's area enters exactly through r_eq; what is left is its staircase surface
    // (local wobble up to h/2 that averages around the circle to O(h²/R) ≈ 0.03 h) and the
    // midpoint sampling of c (≲ h²/(12 w) ≈ 0.005 h): tolerance 0.05 h (measured: 0.003 h linear,
    // 0.012 h power), against the curvature term a − m0 ≈ 0.36 h (linear) it must resolve.
    EXPECT_NEAR(r.zone_depth_m[0], a_closed, 0.05 * h) << profile.describe();
    // Deeper than the flat-face value m0 (the outer ring is larger than the inner).
    EXPECT_GT(r.zone_depth_m[0], m0) << profile.describe();
    EXPECT_LE(largest_imbalance_px(disc, m), kConservedPx) << profile.describe();

    // Every pixel: c = c(σ + a) with σ the signed distance from the original surface by brute
    // force (pixel centres: TiC pixels to the nearest binder pixel, binder pixels to the nearest
    // TiC pixel, minus h/2), to float precision (1e-6).
    std::vector<std::size_t> tic, binder;
    for (std::size_t k = 0; k < disc.size(); ++k)
      (disc.phase[k] == std::uint8_t(Phase::TiC) ? tic : binder).push_back(k);
    const auto nearest2 = [&](std::size_t k, const std::vector<std::size_t>& to) {
      long best = std::numeric_limits<long>::max();
      const long kx = long(k % n), ky = long(k / n);
      for (std::size_t q : to) {
        const long dx = kx - long(q % n), dy = ky - long(q / n);
        best = std::min(best, dx * dx + dy * dy);
      }
      return double(best);
    };
    for (std::size_t k = 0; k < disc.size(); k += 7) {  // every 7th pixel keeps it fast
      const bool inside = disc.phase[k] == std::uint8_t(Phase::TiC);
      const double rho = std::sqrt(nearest2(k, inside ? binder : tic));
      const double sigma = (inside ? -1.0 : 1.0) * (rho - 0.5) * h;
      const double c = profile.tic_fraction(sigma + r.zone_depth_m[0]);
      ASSERT_NEAR(m.tic_fraction[k], c, 1e-6) << "pixel " << k;
      const Phase expected = c >= 1.0 ? Phase::TiC : c > 0 ? Phase::Transition : Phase::Binder;
      // float(c) may round a c within 6e-8 of 1 up to 1: such a pixel stays TiC.
      if (std::abs(c - 1.0) > 1e-6) {
        ASSERT_EQ(Phase(m.phase[k]), expected) << "pixel " << k;
      }
    }
  }
}

TEST(ZonePlacement, ZonesThatMeetEachConserve) {
  // Two slabs 4 pixels apart (0.4 μm: less than the ~0.4 μm each zone reaches out, so they
  // meet). The nearest original face decides which slab a binder pixel belongs to; each slab
  // still balances its own pixels, and the symmetric pair draws a symmetric c.
  const int nx = 20, ny = 100;
  PhaseMap m0 = drawn(nx, ny, kH, [](int, int iy) { return iy >= 10 && iy < 40; });
  for (int iy = 44; iy < 74; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = m0.index(ix, iy);
      m0.phase[k] = std::uint8_t(Phase::TiC);
      m0.tic_fraction[k] = 1.0f;
      m0.particle_id[k] = 1;
    }
  PhaseMap m = m0;
  const TransitionProfile profile = TransitionProfile::linear(0.8e-6);
  const InterfaceReport r = apply_wide_interface(m, profile, true, ZonePlacement::Dissolution);
  EXPECT_LE(largest_imbalance_px(m0, m), kConservedPx);
  // Mirror symmetry about the gap's middle (y = 42 px): both slabs see the same distances, summed
  // in another pixel order (round-off: depth to 1e-12 of w, c to float precision 1e-6).
  EXPECT_NEAR(r.zone_depth_m[0], r.zone_depth_m[1], 1e-12 * 0.8e-6);
  for (int j = 0; j < 2; ++j)
    EXPECT_NEAR(m.tic_fraction[m.index(3, 41 - j)], m.tic_fraction[m.index(3, 42 + j)], 1e-6) << j;
  // Every gap pixel is zone (no pure binder left between them), owned by its nearer slab.
  for (int iy = 40; iy < 44; ++iy) {
    EXPECT_EQ(Phase(m.phase[m.index(3, iy)]), Phase::Transition) << iy;
    EXPECT_EQ(m.particle_id[m.index(3, iy)], iy < 42 ? 0 : 1) << iy;
  }
  // Each face reaches less far out than a free face, so each slab dissolves less than a free
  // face would (w/2 on a free flat face, test above).
  EXPECT_LT(r.zone_depth_m[0], 0.4e-6);
}

TEST(ZonePlacement, TheMapEdgeIsNotASurfaceAndThePeriodicWrapIsOneParticle) {
  // A disc whose centre lies 0.5 μm inside the left edge of the map.
  const double h = kH, radius = 1.5e-6;
  const int nx = 60, ny = 60;
  const auto inside = [&](double dx, double dy) { return dx * dx + dy * dy <= radius * radius; };
  PhaseMap cut = drawn(nx, ny, h, [&](int ix, int iy) {
    return inside((ix + 0.5) * h - 0.5e-6, (iy + 0.5) * h - 3e-6);
  });
  const TransitionProfile profile = TransitionProfile::linear(0.8e-6);
  // Non-periodic: beyond the edge is unknown, not binder melt. The edge pixel on the centre row
  // is ~1.4 μm from the nearest binder pixel (> w): it stays TiC.
  PhaseMap open = cut;
  apply_wide_interface(open, profile, false, ZonePlacement::Dissolution);
  EXPECT_EQ(Phase(open.phase[open.index(0, 30)]), Phase::TiC);
  EXPECT_LE(largest_imbalance_px(cut, open), kConservedPx);
  // Periodic: the same pixels are a particle that wraps to the right edge (one id, one balance);
  // its zone continues across the wrap.
  PhaseMap wrapped = cut;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = nx - 12; ix < nx; ++ix)
      if (inside((ix + 0.5) * h - 0.5e-6 - nx * h, (iy + 0.5) * h - 3e-6)) {
        const std::size_t k = wrapped.index(ix, iy);
        wrapped.phase[k] = std::uint8_t(Phase::TiC);
        wrapped.tic_fraction[k] = 1.0f;
        wrapped.particle_id[k] = 0;
      }
  PhaseMap periodic = wrapped;
  apply_wide_interface(periodic, profile, true, ZonePlacement::Dissolution);
  EXPECT_LE(largest_imbalance_px(wrapped, periodic), kConservedPx);
  // Mirror image about the particle's centre (x = 0.5 μm, between columns 4 and 5) across the
  // wrap: column 5 + d against 4 - d; exact (the same integer distances, the same depth).
  for (int d = 0; d < 20; ++d)
    ASSERT_EQ(periodic.tic_fraction[periodic.index((5 + d) % nx, 30)],
              periodic.tic_fraction[periodic.index((4 - d + nx) % nx, 30)])
        << d;
  // And the zone does cross: the wrapped side has transition pixels of this particle.
  EXPECT_EQ(Phase(periodic.phase[periodic.index(nx - 12, 30)]), Phase::Transition);
}

TEST(ZonePlacement, GeneratedMapsHaveParticlesAcrossTheWrapAndStillConserve) {
  // The packed maps are periodic: particles cut by an edge continue at the opposite edge.
  const TransitionProfile profile = TransitionProfile::linear(0.8e-6);
  const StructureParameters p = scene(2, profile, ZonePlacement::Dissolution);
  const PhaseMap before = before_zones(p);
  std::vector<int> left, right;
  for (int iy = 0; iy < before.ny; ++iy) {
    const std::size_t a = before.index(0, iy), b = before.index(before.nx - 1, iy);
    if (before.phase[a] == std::uint8_t(Phase::TiC) && before.phase[b] == std::uint8_t(Phase::TiC))
      left.push_back(before.particle_id[a]), right.push_back(before.particle_id[b]);
  }
  ASSERT_FALSE(left.empty());  // some particle does cross the wrap
  EXPECT_EQ(left.front(), right.front());
  EXPECT_LE(largest_imbalance_px(before, generate_structure(p).map), kConservedPx);
}
