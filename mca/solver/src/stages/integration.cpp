// Velocity Verlet of the automata (integration.hpp).
#include "integration.hpp"

#include <algorithm>

#include "cermet/mca/state.hpp"

namespace cermet::mca::stages {

namespace {

/// Half kick of the translation of automaton i; damping's share of the kinetic energy is booked
/// as damping work.
template <bool Damping>
inline void half_kick_translation(const KickView& v, std::size_t i, double lf,
                                  const StepClock& clock) {
  const std::uint8_t mo = v.motion[i];
  double vx = (mo & kPrescribedX) ? v.prescribed_vx[i] * lf
                                  : v.vx[i] + clock.half_dt_s * v.fx[i] * v.inv_mass[i];
  double vy = (mo & kPrescribedY) ? v.prescribed_vy[i] * lf
                                  : v.vy[i] + clock.half_dt_s * v.fy[i] * v.inv_mass[i];
  if constexpr (Damping) {
    const double ke0 = vx * vx + vy * vy;
    if (!(mo & kPrescribedX)) vx *= clock.damping_factor;
    if (!(mo & kPrescribedY)) vy *= clock.damping_factor;
    v.damping_work[i] += 0.5 * v.mass[i] * (ke0 - vx * vx - vy * vy);
  }
  v.vx[i] = vx;
  v.vy[i] = vy;
}

}  // namespace

KickView kick_view_of(AutomatonArrays& a) {
  return {a.motion.data(),
          a.prescribed_vx.data(),
          a.prescribed_vy.data(),
          a.fx.data(),
          a.fy.data(),
          a.torque.data(),
          a.mass.data(),
          a.inv_mass.data(),
          a.inv_inertia.data(),
          a.vx.data(),
          a.vy.data(),
          a.omega.data(),
          a.damping_work.data()};
}

DriftView drift_view_of(AutomatonArrays& a) {
  return {kick_view_of(a), a.dx_step.data(), a.dy_step.data(), a.dtheta_step.data(),
          a.ux.data(),     a.uy.data(),      a.theta.data()};
}

template <bool Rotation, bool Damping>
void drift(const DriftView& v, std::size_t begin, std::size_t end, double load_factor,
           const StepClock& clock) {
  const KickView& k = v.kick;
  const double dt = clock.dt_s;
  for (std::size_t i = begin; i < end; ++i) {
    half_kick_translation<Damping>(k, i, load_factor, clock);
    const double vx = k.vx[i], vy = k.vy[i];
    double w = 0;
    if constexpr (Rotation)
      if (!(k.motion[i] & kFixedSpin))
        w = k.omega[i] + clock.half_dt_s * k.torque[i] * k.inv_inertia[i];
    k.omega[i] = w;
    v.dx_step[i] = vx * dt;
    v.dy_step[i] = vy * dt;
    v.ux[i] += v.dx_step[i];
    v.uy[i] += v.dy_step[i];
    if constexpr (Rotation) {
      v.dtheta_step[i] = w * dt;
      v.theta[i] += v.dtheta_step[i];
    }
  }
}

template <bool Rotation, bool Damping>
void kick(const KickView& v, std::size_t begin, std::size_t end, double load_factor,
          const StepClock& clock) {
  for (std::size_t i = begin; i < end; ++i) {
    half_kick_translation<Damping>(v, i, load_factor, clock);
    if constexpr (Rotation)
      if (!(v.motion[i] & kFixedSpin))
        v.omega[i] += clock.half_dt_s * v.torque[i] * v.inv_inertia[i];
  }
}

void grip_reactions(const GripView& v, double lf_mid, double lf_new, double half_dt,
                    double& external_work) {
  for (std::size_t g = 0; g < v.count; ++g) {
    const std::uint32_t i = v.automata[g];
    const std::uint8_t mo = v.motion[i];
    double fx = 0, fy = 0;
    if (mo & kPrescribedX)
      fx = v.mass[i] * v.prescribed_vx[i] * (lf_new - lf_mid) / half_dt - v.fx[i];
    if (mo & kPrescribedY)
      fy = v.mass[i] * v.prescribed_vy[i] * (lf_new - lf_mid) / half_dt - v.fy[i];
    external_work += 0.5 * ((v.grip_fx[g] + fx) * v.dx_step[i] * ((mo & kPrescribedX) ? 1 : 0) +
                            (v.grip_fy[g] + fy) * v.dy_step[i] * ((mo & kPrescribedY) ? 1 : 0));
    v.grip_fx[g] = fx;
    v.grip_fy[g] = fy;
  }
}

double largest_move2(const double* ux, const double* uy, const double* ux_at_build,
                     const double* uy_at_build, std::size_t begin, std::size_t end) {
  double max_move2 = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double ex = ux[i] - ux_at_build[i], ey = uy[i] - uy_at_build[i];
    max_move2 = std::max(max_move2, ex * ex + ey * ey);
  }
  return max_move2;
}

#define CERMET_INTEGRATION(R, D)                                                                   \
  template void drift<R, D>(const DriftView&, std::size_t, std::size_t, double, const StepClock&); \
  template void kick<R, D>(const KickView&, std::size_t, std::size_t, double, const StepClock&);
CERMET_INTEGRATION(false, false)
CERMET_INTEGRATION(false, true)
CERMET_INTEGRATION(true, false)
CERMET_INTEGRATION(true, true)
#undef CERMET_INTEGRATION

}  // namespace cermet::mca::stages
