// The MCA's side of the interface-gradient operator (docs/theory/interface-gradient.md §3): the
// automata's σ_int at their reference centres, interpolated on the lattice triangles of a real
// model (hexagonal packing, shifted odd rows, specimen edges), must carry a linear field to the
// operator unchanged.
#include <gtest/gtest.h>

#include <cmath>

#include "cermet/mca/interface_metrics.hpp"
#include "mca_test_support.hpp"

namespace cermet::mca {
namespace {

TEST(InterfaceMetrics, LinearAutomatonStressReachesTheOperatorExactly) {
  // 20 × 12 μm, one particle of radius 3 μm in the middle, 0.1 μm pixels, d = 0.4 μm.
  scene::Specimen sp;
  sp.width_m = 20e-6;
  sp.height_m = 12e-6;
  mixture::PhaseMap map(200, 120, 0.1e-6);
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i)
      if (std::hypot(map.x_centre(i) - 10e-6, map.y_centre(j) - 6e-6) < 3e-6) {
        const std::size_t k = map.index(i, j);
        map.phase[k] = std::uint8_t(mixture::Phase::TiC);
        map.tic_fraction[k] = 1.0f;
        map.particle_id[k] = 0;
      }
  ModelOptions o;
  o.automaton_size_m = 0.4e-6;
  Model m = build_model(map, test_support::law_of(test_support::nicr()), sp, o);
  // Uniaxial σ_xx = a + b·x (σ_int = |σ_xx|, positive here): linear in the reference centres.
  const double a = 200e6, b = 30e6 / 1e-6;
  auto& at = m.automata;
  for (std::size_t i = 0; i < at.size(); ++i) {
    at.sxx[i] = a + b * at.ref_x[i];
    at.syy[i] = at.sxy[i] = at.szz[i] = 0;
  }
  const mixture::GradientRegion everywhere;
  const mixture::GridField field = automaton_stress_field(m, everywhere);
  EXPECT_DOUBLE_EQ(field.resolution_m, 0.4e-6);
  scene::InterfaceMetricSettings metric;
  const auto r = mixture::interface_gradient(
      m.phase_map, field, scene::gradient_settings(metric, field.resolution_m), everywhere);
  // The particle lies 3 μm from every edge: every path runs its full length inside the lattice.
  ASSERT_GT(r.paths.size(), 200u);
  for (const auto& p : r.paths) {
    EXPECT_TRUE(p.full_length);
    // Barycentric on the lattice triangles and bilinear on the pixel grid are both exact for a
    // linear field: round-off only (values ~1e9 Pa over h = 4e-7 m: 1e-9 relative).
    EXPECT_NEAR(p.max_Pa_per_m, std::abs(b * p.nx), 1e-9 * b);
    EXPECT_NEAR(p.mean_Pa_per_m, std::abs(b * p.nx), 1e-9 * b);
  }
  EXPECT_EQ(interface_gradient_metrics(m, metric, everywhere)["paths"], r.paths.size());
}

}  // namespace
}  // namespace cermet::mca
