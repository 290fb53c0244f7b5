#pragma once
// The lattice stages of the time step as unit-stride loops over runs (lattice_runs.hpp,
// docs/theory/kernel-layout.md): pair kinematics, the pair elastic update, the automata's
// averaged stress, their mean-stress increments and the force gather. Each takes an explicit
// view of the arrays it reads and writes. Compiled with auto-vectorisation (this translation
// unit only); every loop body is element-wise with IEEE operations (+, ×, /, √ and FMA formed
// the same way in the vector body and the scalar remainder), so the numbers do not depend on
// the vector width or on where runs start — tested against runs of length one. Missing faces
// read a run of zeros: they add exact zeros, as in the padded six-slot loops before.
#include "lattice_runs.hpp"

namespace cermet::mca::stages {

/// What the step's relative motion of a pair is computed from.
struct MotionView {
  double *q_i, *q_j;  ///< centre-to-contact distances (the pair update changes them)
  const double *ref_x, *ref_y, *ux, *uy, *dx_step, *dy_step, *dtheta_step, *shear_Pa;
};

/// The motion view of the state's automata and pairs.
MotionView motion_view_of(AutomatonArrays& automata, PairArrays& pairs);

struct KinematicsView {
  MotionView motion;
  const std::uint8_t* state;
  double *nx, *ny, *deps_i, *deps_j;
};
/// The current normal and the predictor side strains (from the step's normal relative
/// displacement, split by shear stiffness).
template <bool Rotation>
void pair_kinematics(const KinematicsView& v, const PairRun* first, const PairRun* last);

struct PairUpdateView {
  MotionView motion;
  const std::uint8_t* state;
  const double *mean_coupling, *mean_increment;
  double *sigma, *tau;
  double* unlinked_dl;  ///< the step's tangential slip, written for unlinked pairs only
};
/// The final split with σ_ij = σ_ji, the increments of σ and τ, the new q of linked pairs.
template <bool Rotation>
void pair_update(const PairUpdateView& v, const PairRun* first, const PairRun* last);

/// The step's tangential slip of one pair, as pair_update computes it (for a bond that breaks in
/// this step: it was linked when the update ran, and its contact friction needs the slip).
template <bool Rotation>
double step_slip(const MotionView& v, std::uint32_t pair, std::uint32_t i, std::uint32_t j);

struct FaceStressView {
  const std::uint8_t* state;
  const double *q_i, *q_j, *nx, *ny, *sigma, *tau;
  double *sxx, *syy, *sxy;
  const double* zeros;              ///< at least the longest run: a missing face reads zeros
  const std::uint8_t* zero_states;  ///< as long, PairState::Linked
};
/// Averaged stress σ = A⁻¹·M over the faces that carry force (in-plane tensor).
void averaged_stress(const FaceStressView& v, const FaceRun* first, const FaceRun* last,
                     double face_over_area);

struct MeanIncrementView {
  const double *q_i, *q_j, *deps_i, *deps_j, *mean_factor;
  double* mean_increment;
  const double* zeros;
};
/// Δσ_mean = K_eff·(S/Ω)·Σ q·Δε_side.
void mean_increment(const MeanIncrementView& v, const FaceRun* first, const FaceRun* last);

struct GatherView {
  const double *fx, *fy, *torque_i, *torque_j;  ///< per pair
  double *force_x, *force_y, *torque;           ///< per automaton
  const double* zeros;
};
/// Each automaton's force and torque from its faces, summed in slot order.
template <bool Rotation>
void gather_forces(const GatherView& v, const FaceRun* first, const FaceRun* last);

struct BondForceView {
  // per automaton
  const std::uint8_t* yielded;
  const double *ret_centre, *ret_centre_scale, *ret_dev_scale, *inv_shear_Pa;
  const double *sxx, *syy, *sxy, *szz;
  // per pair
  const std::uint8_t* state;
  const double *q_i, *q_j, *nx, *ny, *compression_tension_ratio, *compressive_strength_Pa;
  double *sigma, *tau, *fx, *fy, *torque_i, *torque_j;
  /// 1 where the solver must finish the pair: unlinked (contact), or its bond breaks now.
  std::uint8_t* needs_finish;
  /// 1 where the fracture test waits for the surface automata's patch fit (after the sweep).
  const std::uint8_t* deferred_fracture;
  double contact_length_m;  ///< S
};
/// Forces of the linked bonds: each side's plastic correction combined in series, the
/// Drucker–Prager test at the contact point (breaking bonds and unlinked pairs are flagged in
/// needs_finish for the solver's scalar pass), σ, τ and the pair forces and torques.
template <bool Plastic, bool Fracture, bool Rotation, bool PlaneStrain>
void linked_bond_forces(const BondForceView& v, const PairRun* first, const PairRun* last);

}  // namespace cermet::mca::stages
