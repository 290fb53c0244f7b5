#pragma once
// The one penalty-contact law of the solver (docs/theory/fracture.md §3, load-points.md §1):
// lattice pairs whose bond broke, cell-list contacts between automata that were never
// neighbours, and the automaton-penalty rule of the rigid cylinders. Two bodies in contact
// over a compliance length L carry, per unit face length S (stresses in Pa):
//
//   σ = M_n·g/L                         for a gap g < 0 (compression only), else σ = τ = 0
//   τ_trial = τ_old + M_t·Δs/L,   τ = clamp(τ_trial, −μ|σ|, μ|σ|)        (Coulomb cap)
//   slip work   S·|τ|·|τ_trial − τ|·L/M_t     (the slip beyond the tangential spring)
//   stored      S·L·σ²/(2·M_n) + S·L·τ²/(2·M_t)
//
// with M_n, M_t the normal and tangential moduli of the contact. A lattice pair: M_n the
// harmonic mean of the two contact moduli, M_t twice the harmonic shear modulus, L its contact
// distance r0; a cell-list contact the same with L = d; a cylinder pushing one automaton:
// the automaton's own moduli over its half size (the cylinder is rigid). Written once so that
// the three agree term for term; the expressions are in the order the solver has always
// evaluated them (the results are bitwise those of the three former copies).
#include <algorithm>
#include <cmath>

namespace cermet::mca::stages {

struct PenaltyLaw {
  double normal_modulus_Pa;   ///< M_n
  double tangent_modulus_Pa;  ///< M_t
  double length_m;            ///< L
};

struct ContactTraction {
  double sigma_Pa = 0;           ///< normal stress (negative in compression)
  double tau_Pa = 0;             ///< tangential stress after the Coulomb cap
  double slip_work_J_per_m = 0;  ///< dissipated by slip in this step
};

/// σ and τ of the contact for the gap g and the step's tangential slip Δs (friction μ ≥ 0;
/// μ = 0 is frictionless: τ = 0 and no slip work).
inline ContactTraction penalty_contact(const PenaltyLaw& law, double gap_m, double tau_old_Pa,
                                       double slip_m, double mu, double S) {
  ContactTraction c;
  if (!(gap_m < 0)) return c;
  c.sigma_Pa = law.normal_modulus_Pa * gap_m / law.length_m;
  if (mu > 0) {
    const double trial = tau_old_Pa + law.tangent_modulus_Pa * slip_m / law.length_m;
    const double cap = mu * std::abs(c.sigma_Pa);
    c.tau_Pa = std::clamp(trial, -cap, cap);
    if (c.tau_Pa != trial)
      c.slip_work_J_per_m = S * std::abs(c.tau_Pa) * std::abs(trial - c.tau_Pa) * law.length_m /
                            law.tangent_modulus_Pa;
  }
  return c;
}

/// Energy of the normal spring, S·L·σ²/(2·M_n).
inline double normal_energy(const PenaltyLaw& law, double sigma_Pa, double S) {
  return 0.5 * S * law.length_m * sigma_Pa * sigma_Pa / law.normal_modulus_Pa;
}
/// Energy of the tangential spring, S·L·τ²/(2·M_t).
inline double tangent_energy(const PenaltyLaw& law, double tau_Pa, double S) {
  return S * law.length_m * tau_Pa * tau_Pa / (2.0 * law.tangent_modulus_Pa);
}

}  // namespace cermet::mca::stages
