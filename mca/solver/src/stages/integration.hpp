#pragma once
// Velocity Verlet for the automata (docs/theory/integration.md §1): the half kick with the
// forces of the step's start and the drift (one stage of the fused sweep), and the second half
// kick with the new forces after the gather. Prescribed components take their velocity
// λ·v_prescribed instead of a kick; mass-proportional damping, when the scene asks for it, is a
// compiled variant (Damping), not a branch per automaton.
#include <cstddef>
#include <cstdint>

#include "cermet/mca/state.hpp"

namespace cermet::mca::stages {

struct KickView {
  const std::uint8_t* motion;  ///< Motion flags
  const double *prescribed_vx, *prescribed_vy;
  const double *fx, *fy, *torque;  ///< the step's forces (N/m) and torques (N)
  const double *mass, *inv_mass, *inv_inertia;
  double *vx, *vy, *omega;
  double* damping_work;  ///< what damping took from each automaton (J/m)
};

struct DriftView {
  KickView kick;
  double *dx_step, *dy_step, *dtheta_step;  ///< the step's displacement and rotation
  double *ux, *uy, *theta;
};

/// The views of the automata's arrays.
KickView kick_view_of(AutomatonArrays& automata);
DriftView drift_view_of(AutomatonArrays& automata);

struct StepClock {
  double dt_s, half_dt_s;
  double damping_factor;  ///< exp(−η·Δt/2), applied per half kick (Damping only)
};

/// Half kick with the last step's forces at load factor λ(t + Δt/2), then the move of
/// automata [begin, end).
template <bool Rotation, bool Damping>
void drift(const DriftView& v, std::size_t begin, std::size_t end, double load_factor,
           const StepClock& clock);

/// Second half kick of automata [begin, end) with the gathered forces, at λ(t + Δt).
template <bool Rotation, bool Damping>
void kick(const KickView& v, std::size_t begin, std::size_t end, double load_factor,
          const StepClock& clock);

/// The grips' reactions: the force that keeps each prescribed component on its velocity,
/// F = m·Δv/(Δt/2) − F_internal over the second half kick, stored per grip in grip_f*, and the
/// work F·Δx of the step (trapezoid in the force) added to external_work_J_per_m in grip order.
struct GripView {
  const std::uint32_t* automata;  ///< the automata with a prescribed component
  std::size_t count;
  const std::uint8_t* motion;
  const double *mass, *prescribed_vx, *prescribed_vy, *fx, *fy, *dx_step, *dy_step;
  double *grip_fx, *grip_fy;  ///< in: last step's; out: this step's
};
void grip_reactions(const GripView& v, double load_factor_mid, double load_factor_new,
                    double half_dt_s, double& external_work_J_per_m);

/// The largest squared displacement of automata [begin, end) since the neighbour lists were
/// built (the rebuild test: half the skin).
double largest_move2(const double* ux, const double* uy, const double* ux_at_build,
                     const double* uy_at_build, std::size_t begin, std::size_t end);

}  // namespace cermet::mca::stages
