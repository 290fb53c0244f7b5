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
  // The iteration starts from the better of two lower bounds of the root (the Newton step from
  // Δλ = 0 and the radial-return estimate) and stops a step early when the Newton error bound
  // says the step lands within the tolerance. An MCA step takes a yielding automaton ~1e-4 past
  // its yield stress: one evaluation there (the estimate is within (k·Δλ)² ~ 1e-8 of the root);
  // two within 1 %; the large steps of FE load increments within 6 — the old start (radial
  // estimate, then doubling to bracket) took 2–4, 3–4 and up to 6.
  const auto p = params();
  for (const double scale : {1.000001, 1.0001, 1.01, 1.3, 3.0, 30.0}) {
    for (const PlaneStress3 dir : {PlaneStress3{1, 0, 0, 0}, PlaneStress3{1, -1, 0, 0},
                                   PlaneStress3{1, 1, 0, 0}, PlaneStress3{0.3, 0.2, 0.9, 0}}) {
      const double k = scale * sy / stress_intensity(dir);
      const PlaneStress3 trial{k * dir.xx, k * dir.yy, k * dir.xy, 0};
      const auto r = plane_stress_return(trial, 0.0, p);
      ASSERT_TRUE(r.yielded);
      EXPECT_LE(r.iterations, scale <= 1.0001 ? 1
                              : scale <= 1.01 ? 2
                                              : 6)
          << scale << " dir " << dir.xx << "," << dir.yy << "," << dir.xy;
      EXPECT_NEAR(stress_intensity(apply_return(trial, r, true)),
                  sy + p.hardening_modulus_Pa * r.plastic_strain_increment, 1e-9 * sy);
    }
  }
}

TEST(J2Return, PlaneStressReturnMatchesABisectionOfTheConsistencyCondition) {
  // An independent solve of the same scalar equation: bisection on Δλ of
  // σ_eq(Δλ) = σ_y0 + H·(2/3)·Δλ·σ_eq(Δλ), 200 halvings (to the last bit), for MCA-sized and
  // FE-sized steps in four directions. The returned mode factors must agree to 1e-10: the
  // return's tolerance is 1e-12 σ_y0 on the residual, and dφ/dΔλ ~ k·σ turns that into ~1e-12
  // on k·Δλ, well inside 1e-10 even where the early stop skipped the last check.
  const auto p = params();
  const double ka = E / (3 * (1 - nu)), kb = 2 * p.shear_modulus_Pa, H = p.hardening_modulus_Pa;
  for (const double scale : {1.0000001, 1.0001, 1.01, 1.3, 3.0}) {
    for (const PlaneStress3 dir : {PlaneStress3{1, 0, 0, 0}, PlaneStress3{1, -1, 0, 0},
                                   PlaneStress3{1, 1, 0, 0}, PlaneStress3{0.3, 0.2, 0.9, 0}}) {
      const double k = scale * sy / stress_intensity(dir);
      const double a = 0.5 * k * (dir.xx + dir.yy), b = 0.5 * k * (dir.xx - dir.yy), s = k * dir.xy;
      const auto phi = [&](double dl) {
        const double fa = 1 / (1 + ka * dl), fb = 1 / (1 + kb * dl);
        const double eq = std::sqrt(a * a * fa * fa + 3 * (b * b + s * s) * fb * fb);
        return eq - sy - H * (2.0 / 3.0) * dl * eq;
      };
      double lo = 0, hi = 1e-6;
      while (phi(hi) > 0) hi *= 2;
      for (int i = 0; i < 200; ++i) (phi(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
      const double dl = 0.5 * (lo + hi);
      const PlaneStress3 trial{a + b, a - b, s, 0};
      const auto r = plane_stress_return(trial, 0.0, p);
      ASSERT_TRUE(r.yielded);
      EXPECT_NEAR(r.centre_scale, 1 / (1 + ka * dl), 1e-10) << scale;
      EXPECT_NEAR(r.deviator_scale, 1 / (1 + kb * dl), 1e-10) << scale;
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
