// Narrow and wide interfaces: graded zones fall monotonically from 1 to 0 across w; where two
// zones meet the nearer particle wins; narrow maps have no transition pixels.
#include <gtest/gtest.h>

#include <cmath>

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

constexpr double kWidth = 0.8e-6;
constexpr double kPi = 3.14159265358979323846;

/// Zones grown outward (zone_placement = outward): the geometry of the profile itself. Zones by
/// dissolution: test_zone_placement.cpp.
GeneratedStructure wide(const TransitionProfile& profile) {
  StructureParameters p = t::small_scene();
  p.interface.kind = InterfaceKind::Wide;
  p.interface.profile = profile;
  p.interface.zone_placement = ZonePlacement::Outward;
  return generate_structure(p);
}

/// Walks from each particle's centre outward along 8 directions and checks the c sequence beyond
/// the particle: it starts near 1, never rises, and is 0 (binder) from s = w on. Rays that meet
/// another particle's zone are cut there (that zone may rise again: the next particle).
void check_rays(const GeneratedStructure& g, const TransitionProfile& profile) {
  const PhaseMap& m = g.map;
  const double h = m.pixel_size_m;
  int rays = 0;
  for (std::size_t id = 0; id < g.packing.particles.size(); ++id) {
    const Particle& p = g.packing.particles[id];
    for (int dir = 0; dir < 8; ++dir) {
      const double ux = std::cos(dir * kPi / 4), uy = std::sin(dir * kPi / 4);
      double prev = 1.0;
      bool outside = false, cut = false;
      for (double r = 0; r < p.circumscribed_radius_m() + kWidth + 2 * h && !cut; r += 0.25 * h) {
        const std::size_t k =
            m.index_at_point(std::fmod(p.x_m + r * ux + m.width_m(), m.width_m()),
                             std::fmod(p.y_m + r * uy + m.height_m(), m.height_m()));
        const Phase phase = Phase(m.phase[k]);
        if (phase == Phase::TiC) {
          cut = outside;  // a TiC pixel after leaving the particle: another particle
          continue;
        }
        if (!outside) {
          // First pixel beyond the surface: at most ~1.2 pixels from the nearest TiC pixel on a
          // sampled ray, so c ≥ profile(h) (minus float rounding 1e-6).
          outside = true;
          EXPECT_GE(m.tic_fraction[k], profile.tic_fraction(h) - 1e-6);
        }
        if (phase == Phase::Transition && m.particle_id[k] != std::int32_t(id)) {
          cut = true;  // another particle is nearer from here on: its zone, its profile
          continue;
        }
        // Monotone fall; 1e-6 absorbs float storage of c.
        EXPECT_LE(m.tic_fraction[k], prev + 1e-6) << "particle " << id << " direction " << dir;
        prev = m.tic_fraction[k];
      }
      rays += !cut;
      // Rays that got through the whole zone must end in plain binder (c = 0 beyond w).
      if (!cut) {
        EXPECT_EQ(prev, 0.0) << "particle " << id << " direction " << dir;
      }
    }
  }
  EXPECT_GT(rays, 20);  // enough rays cross a whole zone to make the test mean something
}

}  // namespace

TEST(InterfaceZone, NarrowMapHasNoTransitionPixels) {
  const GeneratedStructure g = generate_structure(t::small_scene());
  EXPECT_EQ(t::count_phase(g.map, Phase::Transition), 0u);  // exact: narrow draws no zone
}

TEST(InterfaceZone, LinearZoneFallsFromOneToZeroAcrossTheWidth) {
  const TransitionProfile profile = TransitionProfile::linear(kWidth);
  const GeneratedStructure g = wide(profile);
  check_rays(g, profile);
  // Every pixel: transition exactly where 0 < s < w (s from an independent distance transform of
  // the finished map), binder beyond; c = profile(s) to float precision (1e-6).
  const PhaseMap& m = g.map;
  const auto near = cermet::mixture::nearest_particle_field(m, true);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const Phase phase = Phase(m.phase[k]);
    if (phase == Phase::TiC || phase == Phase::TiCSecondary) continue;
    const double s = distance_from_surface_m(near.distance2_px[k], m.pixel_size_m);
    EXPECT_EQ(phase == Phase::Transition, s < kWidth) << "pixel " << k;
    EXPECT_NEAR(m.tic_fraction[k], profile.tic_fraction(s), 1e-6) << "pixel " << k;
  }
  // The zone adds TiC outside the particles, the particle fraction stays on target (±0.01).
  EXPECT_NEAR(particle_area_fraction(m), 0.5, 0.01);
  EXPECT_GT(m.tic_area_fraction(), particle_area_fraction(m));
}

TEST(InterfaceZone, PowerAndTableProfilesAlsoFallMonotonically) {
  const TransitionProfile power = TransitionProfile::power_law(kWidth, 2.0);
  check_rays(wide(power), power);
  const TransitionProfile table = TransitionProfile::table({0, 0.3e-6, 0.8e-6}, {48, 12, 0}, "t");
  check_rays(wide(table), table);
}

TEST(InterfaceZone, WhereZonesMeetTheNearerParticleWins) {
  // Two square particles 1.0 μm apart: their 0.8 μm zones overlap between them.
  PhaseMap m(60, 20, 0.1e-6);
  for (int iy = 5; iy < 15; ++iy)
    for (int ix = 0; ix < 60; ++ix) {
      const int id = ix >= 10 && ix < 20 ? 0 : ix >= 30 && ix < 40 ? 1 : -1;
      if (id < 0) continue;
      m.phase[m.index(ix, iy)] = std::uint8_t(Phase::TiC);
      m.tic_fraction[m.index(ix, iy)] = 1.0f;
      m.particle_id[m.index(ix, iy)] = id;
    }
  const TransitionProfile profile = TransitionProfile::linear(kWidth);
  apply_wide_interface(m, profile, false, ZonePlacement::Outward);
  const int iy = 10;
  for (int ix = 20; ix < 30; ++ix) {
    const double s0 = (ix - 19 - 0.5) * 0.1e-6, s1 = (30 - ix - 0.5) * 0.1e-6;
    const std::size_t k = m.index(ix, iy);
    // c of the nearer surface = the larger c of the two zones (float precision 1e-6).
    EXPECT_NEAR(m.tic_fraction[k], std::max(profile.tic_fraction(s0), profile.tic_fraction(s1)),
                1e-6);
    if (s0 != s1) {
      EXPECT_EQ(m.particle_id[k], s0 < s1 ? 0 : 1) << "column " << ix;
    }
  }
}
