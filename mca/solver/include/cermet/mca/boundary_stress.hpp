#pragma once
// Stress recovery at free boundaries (docs/theory/boundary-stress.md): the in-plane tensor of a
// surface automaton (fewer than six linked faces) fitted as a linear stress field in equilibrium
// to the tensors of the automata of its material with six linked faces within two links, and
// evaluated at its centre. The first row of a stepped boundary carries a load pattern of the steps
// (protruding corners low, recessed facets high) that no per-automaton correction can undo; the
// rows behind it carry the smooth field to a few per cent. The fit is a fixed linear combination
// of those tensors, σ^i = Σ_k W_k·σ^k, whose weights depend on the geometry only: computed when
// the set of surface automata changes, applied every step. Exact to round-off for any linear field
// in equilibrium.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cermet/mca/state.hpp"

namespace cermet::mca {

struct InPlaneStress {
  double xx = 0, yy = 0, xy = 0;
};

/// How the automaton tensors of surface automata are formed (scene key mca.boundary_stress).
enum class BoundaryStress {
  FaceCorrected,  ///< σ = sym(A⁻¹·M) of the automaton's own faces (mca-formulation.md §7)
  PatchFit,       ///< the fit over the interior automata of its patch (this header)
};

/// True when automaton i has fewer than six linked faces (a free surface, a crack face).
bool is_surface_automaton(const AutomatonArrays& a, const PairArrays& p, std::size_t i);

/// One term of a patch fit: W (rows xx, yy, xy of the result; columns xx, yy, xy of the tensor
/// of `automaton`).
struct FitWeight {
  std::uint32_t automaton;
  double w[3][3];
};

/// Largest noise amplification Σ_k ‖W_k‖_∞ a fit may have (boundary-stress.md §4): one row of
/// linear extrapolation from two rows has about 3; patches that do not pin a linear field down
/// (a few automata nearly in line) have far more and fall back to the face-corrected tensor.
inline constexpr double kMaxPatchAmplification = 6.0;

/// Appends the weights of the fit at surface automaton i to `out` (surface[k] != 0 marks the
/// surface automata, which the fit does not use). False, appending nothing, where the fit is
/// undefined or amplifies more than kMaxPatchAmplification.
bool patch_fit_weights(const AutomatonArrays& a, const PairArrays& p, std::size_t i,
                       const std::uint8_t* surface, std::vector<FitWeight>& out);

/// Σ_k W_k·σ^k over [first, last) with the automata's current tensors.
inline InPlaneStress apply_patch_fit(const AutomatonArrays& a, const FitWeight* first,
                                     const FitWeight* last) {
  InPlaneStress s;
  for (const FitWeight* t = first; t != last; ++t) {
    const double v[3] = {a.sxx[t->automaton], a.syy[t->automaton], a.sxy[t->automaton]};
    s.xx += t->w[0][0] * v[0] + t->w[0][1] * v[1] + t->w[0][2] * v[2];
    s.yy += t->w[1][0] * v[0] + t->w[1][1] * v[1] + t->w[1][2] * v[2];
    s.xy += t->w[2][0] * v[0] + t->w[2][1] * v[1] + t->w[2][2] * v[2];
  }
  return s;
}

}  // namespace cermet::mca
