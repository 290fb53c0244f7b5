// The shared J2 return map: consistency, and a uniaxial stress path that must reproduce the
// response function Φ (linear hardening: slope E_t beyond yield) exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "cermet/mixture/j2_return.hpp"

using namespace cermet::mixture;

namespace {
constexpr double E = 210e9, nu = 0.3, sy = 350e6, Et = 2e9;
J2Parameters params() {
  J2Parameters p;
  p.youngs_modulus_Pa = E;
  p.poisson_ratio = nu;
  p.shear_modulus_Pa = E / (2 * (1 + nu));
  p.initial_yield_Pa = sy;
  p.hardening_modulus_Pa = E * Et / (E - Et);
  return p;
}

// Plane-stress elastic increment.
PlaneStress3 plane_stress_increment(double exx, double eyy, double gxy) {
  const double f = E / (1 - nu * nu);
  return {f * (exx + nu * eyy), f * (eyy + nu * exx), E / (1 + nu) * gxy, 0};
}
}  // namespace

TEST(J2Return, RadialReturnIsConsistentAndKeepsTheMean) {
  const auto p = params();
  const PlaneStress3 trial{600e6, 100e6, 150e6, 200e6};
  const double eps_p = 0.01;
  const auto r = radial_return_3d(trial, eps_p, p);
  ASSERT_TRUE(r.yielded);
  const PlaneStress3 s = apply_return(trial, r, false);
  EXPECT_NEAR(stress_intensity(s),
              p.initial_yield_Pa + p.hardening_modulus_Pa * (eps_p + r.plastic_strain_increment),
              1e-4);  // on the hardened yield surface, round-off of ~1e-13 relative
  EXPECT_NEAR(mean_stress(s), mean_stress(trial), 1e-4);  // J2 flow is isochoric
}

TEST(J2Return, PlaneStressReturnIsConsistentWithZeroSigmaZZ) {
  const auto p = params();
  const PlaneStress3 trial{700e6, -200e6, 250e6, 0};
  const auto r = plane_stress_return(trial, 0.0, p);
  ASSERT_TRUE(r.yielded);
  const PlaneStress3 s = apply_return(trial, r, true);
  EXPECT_EQ(s.zz, 0.0);
  EXPECT_NEAR(stress_intensity(s),
              p.initial_yield_Pa + p.hardening_modulus_Pa * r.plastic_strain_increment,
              1e-6 * p.initial_yield_Pa);  // Newton converged to 1e-12 relative
}

TEST(J2Return, PlaneStressNewtonConvergesInAFewIterations) {
  // From the radial-return starting guess the safeguarded Newton needs few iterations for small
  // and large plastic steps alike (it runs for every yielding automaton every step).
  const auto p = params();
  for (const double scale : {1.0001, 1.01, 1.3, 3.0, 30.0}) {
    for (const PlaneStress3 dir : {PlaneStress3{1, 0, 0, 0}, PlaneStress3{1, -1, 0, 0},
                                   PlaneStress3{1, 1, 0, 0}, PlaneStress3{0.3, 0.2, 0.9, 0}}) {
      const double k = scale * sy / stress_intensity(dir);
      const PlaneStress3 trial{k * dir.xx, k * dir.yy, k * dir.xy, 0};
      const auto r = plane_stress_return(trial, 0.0, p);
      ASSERT_TRUE(r.yielded);
      // The MCA's per-step returns are small (trial within 1 % of the yield surface): at most 4;
      // steps far beyond yield (FE load increments) within 12.
      EXPECT_LE(r.iterations, scale <= 1.01 ? 4 : 12)
          << scale << " dir " << dir.xx << "," << dir.yy << "," << dir.xy;
      EXPECT_NEAR(stress_intensity(apply_return(trial, r, true)),
                  sy + p.hardening_modulus_Pa * r.plastic_strain_increment, 1e-9 * sy);
    }
  }
}

TEST(J2Return, ElasticStatesAreUntouched) {
  const auto p = params();
  const PlaneStress3 trial{200e6, 50e6, 30e6, 0};
  EXPECT_FALSE(plane_stress_return(trial, 0.0, p).yielded);
  EXPECT_FALSE(radial_return_3d(trial, 0.0, p).yielded);
}

TEST(J2Return, UniaxialPlaneStressPathReproducesTheResponseFunction) {
  // Strain-driven uniaxial tension: ε_xx prescribed, ε_yy found so that σ_yy = 0. The stress must
  // follow Φ: E·ε to yield, then σ_y + E_t(ε − ε_y). Total strain 2 %, 400 steps.
  const auto p = params();
  PlaneStress3 s{};
  double eps_p = 0, exx = 0;
  const double dexx = 0.02 / 400;
  for (int step = 0; step < 400; ++step) {
    double deyy = -nu * dexx;
    PlaneStress3 out{};
    ReturnMapResult r;
    for (int it = 0; it < 60; ++it) {  // secant on σ_yy(Δε_yy) = 0
      const auto trial_of = [&](double d) {
        PlaneStress3 inc = plane_stress_increment(dexx, d, 0);
        PlaneStress3 t{s.xx + inc.xx, s.yy + inc.yy, s.xy + inc.xy, 0};
        r = plane_stress_return(t, eps_p, p);
        return apply_return(t, r, true);
      };
      const double h = 1e-9;
      out = trial_of(deyy);
      const double f0 = out.yy;
      if (std::abs(f0) < 1e-6) break;
      const double f1 = trial_of(deyy + h).yy;
      deyy -= f0 * h / (f1 - f0);
    }
    out = [&] {
      PlaneStress3 inc = plane_stress_increment(dexx, deyy, 0);
      PlaneStress3 t{s.xx + inc.xx, s.yy + inc.yy, s.xy + inc.xy, 0};
      r = plane_stress_return(t, eps_p, p);
      return apply_return(t, r, true);
    }();
    s = out;
    eps_p += r.plastic_strain_increment;
    exx += dexx;
  }
  const double eps_y = sy / E;
  const double expected = sy + Et * (exx - eps_y);
  EXPECT_NEAR(s.xx, expected, 1e-6 * expected);  // exact for linear hardening, up to secant tol
  EXPECT_NEAR(s.yy, 0.0, 1e-3);
  // Plastic incompressibility: total lateral strain ≈ −ν ε_e − ½ ε_p (in-plane)
  EXPECT_NEAR(eps_p, exx - s.xx / E, 1e-9);
}
