#pragma once
// Stress recovery at free boundaries (docs/theory/boundary-stress.md §3): the in-plane tensor of a
// surface automaton (fewer than six linked faces) fitted as a linear field σ(x) = σ0 + (x − x_i)·∇σ
// to the face tractions of the automata with six linked faces within two links, evaluated at its
// centre. The first row of a stepped boundary carries a load pattern of the steps (protruding
// corners low, recessed facets high) that no per-automaton correction can undo; the rows behind it
// carry the smooth field. Exact to round-off for any linear stress field the faces carry.
#include <cstddef>

#include "cermet/mca/state.hpp"

namespace cermet::mca {

struct InPlaneStress {
  double xx = 0, yy = 0, xy = 0;
};

/// How the automaton tensors of surface automata are formed (scene key mca.boundary_stress).
enum class BoundaryStress {
  FaceCorrected,  ///< σ = sym(A⁻¹·M) of the automaton's own faces (mca-formulation.md §7)
  PatchFit,       ///< the linear fit over the interior automata of its patch (this header)
};

/// True when automaton i has fewer than six linked faces (a free surface, a crack face).
bool is_surface_automaton(const AutomatonArrays& a, const PairArrays& p, std::size_t i);

/// The patch fit at surface automaton i (face_over_area = S/Ω). False, leaving `out` alone, when
/// the interior automata of the patch do not determine a linear field (fewer than three, or
/// nearly collinear): the caller keeps the face-corrected tensor.
bool patch_fit_stress(const AutomatonArrays& a, const PairArrays& p, std::size_t i,
                      double face_over_area, InPlaneStress& out);

}  // namespace cermet::mca
