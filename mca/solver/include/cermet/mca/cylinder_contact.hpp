#pragma once
// How a rigid cylinder (a three-point-bending support or the mandrel) pushes the specimen
// (docs/theory/load-points.md). Three rules, per unit thickness:
//
// * LoadPatch (the default, §2): the cylinder bears on the specimen's surface automata through a
//   flat shoe of half-width w, tangent to the cylinder where it faces the specimen (inward normal
//   n₀, tangent t₀). Automaton i, at c_i relative to the cylinder's centre, has the penetration
//   δ_i = R + d/2 − n₀·c_i and the weight ψ_i = ψ(t₀·c_i / w), ψ(s) = cos²(πs/2) for |s| < 1
//   (C1, zero with zero slope at the patch's edges, ∫ψ(t/w)dt = w). The shoe's penetration is
//   the weighted mean δ̄ = Σψ_i·δ_i / Σψ_i, its energy U = ½·K·δ̄² for δ̄ > 0 (K the patch
//   stiffness), and each automaton takes the exact gradient
//     f_i = −∂U/∂c_i = (K·δ̄/Σψ)·[ψ_i·n₀ − (δ_i − δ̄)·ψ'(s_i)/w · t₀]:
//   the load spreads as ψ over the stated width whatever the automaton size, no contact is
//   gained or lost abruptly, and the resultant turns with a tilted surface (the second term).
// * WinklerPad (§4, measured alternative): a Winkler layer of modulus k_w on the cylinder; each
//   surface automaton carries a straight face of length ℓ with the penetration δ − u²/(2R) along
//   it, and F(δ) = k_w·∫ max(0, δ − u²/(2R)) du over |u| ≤ ℓ/2 acts along the centre line.
//   With δ_f = ℓ²/(8R), b = √(2Rδ):
//     0 < δ ≤ δ_f:  F = (4/3)·k_w·b·δ,        U = (8/15)·k_w·b·δ²
//     δ > δ_f:      F = k_w·ℓ·(δ − δ_f/3),    U = (4/15)·k_w·ℓ·δ_f² + k_w·ℓ·[(δ² − δ_f²)/2 − δ_f·(δ
//     − δ_f)/3]
//   F and dF/dδ are continuous; the contact width grows with the load as on a real pad.
// * AutomatonPenalty (§1, the previous rule): every automaton the cylinder overlaps, taken as a
//   disc of radius d/2, is pushed with its own face stiffness k_n = M·S/(d/2).
#include <cmath>

namespace cermet::mca {

enum class CylinderContactLaw { AutomatonPenalty, WinklerPad, LoadPatch };

struct PadFaceResponse {
  double force_N_per_m = 0;   ///< F(δ), per unit thickness
  double energy_J_per_m = 0;  ///< U(δ)
  double stiffness_Pa = 0;    ///< dF/dδ (N/m per m)
};

/// F, U and dF/dδ of one face on a Winkler pad (see the file comment); zero for δ ≤ 0.
inline PadFaceResponse pad_face_response(double penetration_m, double face_length_m,
                                         double cylinder_radius_m, double pad_stiffness_Pa_per_m) {
  PadFaceResponse r;
  const double d = penetration_m, l = face_length_m, k = pad_stiffness_Pa_per_m;
  if (!(d > 0)) return r;
  const double full = l * l / (8.0 * cylinder_radius_m);  // δ_f
  if (d <= full) {
    const double b = std::sqrt(2.0 * cylinder_radius_m * d);
    r.force_N_per_m = (4.0 / 3.0) * k * b * d;
    r.energy_J_per_m = (8.0 / 15.0) * k * b * d * d;
    r.stiffness_Pa = 2.0 * k * b;
  } else {
    r.force_N_per_m = k * l * (d - full / 3.0);
    r.energy_J_per_m = (4.0 / 15.0) * k * l * full * full +
                       k * l * (0.5 * (d * d - full * full) - full * (d - full) / 3.0);
    r.stiffness_Pa = k * l;
  }
  return r;
}

/// The load patch's weight ψ(s) = cos²(πs/2) on |s| < 1 (0 outside) and its derivative dψ/ds.
struct PatchWeight {
  double value = 0, slope = 0;
};
inline PatchWeight patch_weight(double s) {
  if (!(std::abs(s) < 1.0)) return {};
  const double c = std::cos(0.5 * M_PI * s);
  return {c * c, -0.5 * M_PI * std::sin(M_PI * s)};
}

}  // namespace cermet::mca
