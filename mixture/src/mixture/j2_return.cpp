#include "cermet/mixture/j2_return.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cermet::mixture {

ReturnMapResult radial_return_3d(const PlaneStress3& trial, double eq_plastic_strain,
                                 const J2Parameters& p) {
  ReturnMapResult r;
  r.centre = mean_stress(trial);
  r.trial_intensity = stress_intensity(trial);
  r.final_intensity = r.trial_intensity;
  const double yield = p.initial_yield_Pa + p.hardening_modulus_Pa * eq_plastic_strain;
  if (!(r.trial_intensity > yield)) return r;
  // Wilkins: Δε̄_p = (σ_int^trial − σ_y)/(3G + H); the deviator scales by σ_int/σ_int^trial.
  r.yielded = true;
  r.plastic_strain_increment =
      (r.trial_intensity - yield) / (3.0 * p.shear_modulus_Pa + p.hardening_modulus_Pa);
  r.final_intensity = r.trial_intensity - 3.0 * p.shear_modulus_Pa * r.plastic_strain_increment;
  r.deviator_scale = r.final_intensity / r.trial_intensity;
  r.centre_scale = 1.0;
  r.plastic_multiplier = 1.5 * r.plastic_strain_increment / r.final_intensity;
  return r;
}

ReturnMapResult plane_stress_return(const PlaneStress3& trial, double eq_plastic_strain,
                                    const J2Parameters& p) {
  ReturnMapResult r;
  // Modes of the plane-stress problem: a = (σxx+σyy)/2 with modulus E/(1−ν) on (εxx+εyy)/2... and
  // b = (σxx−σyy)/2, σxy with modulus 2G; 3·J2 = a² + 3b² + 3σxy².
  const double a = 0.5 * (trial.xx + trial.yy);
  const double b = 0.5 * (trial.xx - trial.yy);
  const double s = trial.xy;
  const double dev2 = b * b + s * s;
  r.centre = a;
  r.trial_intensity = std::sqrt(a * a + 3.0 * dev2);
  r.final_intensity = r.trial_intensity;
  const double yield0 = p.initial_yield_Pa + p.hardening_modulus_Pa * eq_plastic_strain;
  if (!(r.trial_intensity > yield0)) return r;
  r.yielded = true;
  const double ka = p.youngs_modulus_Pa / (3.0 * (1.0 - p.poisson_ratio));  // a-mode factor
  const double kb = 2.0 * p.shear_modulus_Pa;                               // b, xy modes
  const double H = p.hardening_modulus_Pa;
  // φ(Δλ) = σ_eq(Δλ) − σ_y(Δλ), σ_eq² = a²/(1+ka Δλ)² + 3 dev2/(1+kb Δλ)²,
  // σ_y = σ_y0 + H·(2/3)·Δλ·σ_eq (associated flow: Δε̄_p = (2/3)Δλ σ_eq). Newton on Δλ ≥ 0,
  // bracketed: φ(0) > 0 and φ decreases. (In stress units the residual is well conditioned; its
  // round-off, ~1e-16 σ, limits how well a tiny Δλ can be known, hence the stress-based stop.)
  const auto eval = [&](double dl, double& phi, double& dphi) {
    // One division for both mode factors: fa = 1/(1 + ka Δλ), fb = 1/(1 + kb Δλ).
    const double da = 1.0 + ka * dl, db = 1.0 + kb * dl, inv = 1.0 / (da * db);
    const double fa = db * inv, fb = da * inv;
    const double eq2 = a * a * fa * fa + 3.0 * dev2 * fb * fb;
    const double deq2 = -2.0 * ka * a * a * fa * fa * fa - 6.0 * kb * dev2 * fb * fb * fb;
    const double eq = std::sqrt(eq2);
    const double deq = eq > 0 ? 0.5 * deq2 / eq : 0.0;
    const double y = yield0 + H * (2.0 / 3.0) * dl * eq;
    const double dy = H * (2.0 / 3.0) * (eq + dl * deq);
    phi = eq - y;
    dphi = deq - dy;
  };
  // Start from the Newton step at Δλ = 0, whose φ and φ' the trial state gives without an
  // evaluation: the return's first-order solution, within ~(k·Δλ)² of the root — an MCA step
  // moves a yielding automaton ~1e-4 beyond its yield stress, so k·Δλ ~ 1e-4. φ is decreasing
  // and convex here, so the step stays below the root. The root is bracketed without evaluations:
  // φ(0) > 0, and since σ_eq(Δλ) ≤ σ_eq^trial/(1 + k_min·Δλ) and σ_y ≥ σ_y0, φ ≤ 0 at
  // Δλ_max = (σ_eq^trial/σ_y0 − 1)/k_min. Safeguarded Newton follows. Its error after a step Δ
  // is ½|φ''|Δ² ≤ 2·k_max·|φ'|·Δ² (φ''/φ' ≤ 3·k_max from the 1/(1 + k·Δλ) factors; H ≪ k):
  // when that bound is already below the tolerance the step is the last one, not checked by
  // another evaluation (the MCA calls this for every yielding automaton and step).
  const double k_max = std::max(ka, kb);
  double lo = 0.0;
  double hi = (r.trial_intensity / yield0 - 1.0) / std::min(ka, kb);
  if (!(hi < std::numeric_limits<double>::max())) hi = std::numeric_limits<double>::max();
  const double dphi0 =
      -(ka * a * a + 3.0 * kb * dev2) / r.trial_intensity - H * (2.0 / 3.0) * r.trial_intensity;
  // The radial-return estimate Δε̄_p ≈ (σ_eq − σ_y)/(3G + H), Δλ = (3/2)·Δε̄_p/σ_y_new, is exact
  // for a pure b/xy (deviatoric) state and below the root otherwise (the a mode is the softer,
  // k_a < k_b): the larger of the two lower bounds starts the iteration, which matters for the
  // large steps of FE load increments.
  const double dep_radial = (r.trial_intensity - yield0) / (3.0 * p.shear_modulus_Pa + H);
  const double dl_radial = 1.5 * dep_radial / (yield0 + H * dep_radial);
  double dl = std::min(std::max((r.trial_intensity - yield0) / -dphi0, dl_radial), hi);
  const double tolerance = 1e-12 * yield0;
  double phi = 0, dphi = 0;
  for (int it = 0; it < 60; ++it) {
    r.iterations = it + 1;
    eval(dl, phi, dphi);
    if (std::abs(phi) <= tolerance) break;
    if (phi > 0)
      lo = dl;
    else
      hi = dl;
    double next = dphi < 0 ? dl - phi / dphi : 0.5 * (lo + hi);
    const bool newton = next > lo && next < hi;
    if (!newton) next = 0.5 * (lo + hi);
    const double step = next - dl;
    dl = next;
    if (newton && 2.0 * k_max * std::abs(dphi) * step * step <= tolerance) break;
    if (hi - lo <= 1e-15 * hi) break;
  }
  const double fa = 1.0 / (1.0 + ka * dl), fb = 1.0 / (1.0 + kb * dl);
  r.centre_scale = fa;
  r.deviator_scale = fb;
  r.final_intensity = std::sqrt(a * a * fa * fa + 3.0 * dev2 * fb * fb);
  r.plastic_strain_increment = (2.0 / 3.0) * dl * r.final_intensity;
  r.plastic_multiplier = dl;
  return r;
}

}  // namespace cermet::mixture
