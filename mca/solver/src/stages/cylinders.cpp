// The rigid cylinders (cylinders.hpp).
#include "cylinders.hpp"

#include <algorithm>
#include <cmath>

#include "cermet/mca/cylinder_contact.hpp"
#include "penalty_contact.hpp"

namespace cermet::mca::stages {

double move_cylinders(std::vector<RigidCylinder>& cylinders, double lf, double dt) {
  double fastest = 0;
  for (auto& c : cylinders) {
    c.centre_x_m += c.velocity_x_m_per_s * lf * dt;
    c.centre_y_m += c.velocity_y_m_per_s * lf * dt;
    const double move = std::hypot(c.velocity_x_m_per_s, c.velocity_y_m_per_s) * lf * dt;
    c.travel_m += move;
    fastest = std::max(fastest, move);
  }
  return fastest;
}

namespace {

/// The load patch of a cylinder (docs/theory/load-points.md §2): the shoe's mean penetration
/// δ̄ = Σψ_i·δ_i/Σψ_i over its candidates and the exact gradient of ½·K·δ̄² on each of them, added
/// to the automata's external forces (in candidate order) and, opposite, to the cylinder's.
void push_with_load_patch(RigidCylinder& cyl, const AutomatonArrays& a, double half_size_m,
                          const CylinderPush& out) {
  const double nx0 = cyl.inward_x, ny0 = cyl.inward_y, tx0 = -ny0, ty0 = nx0;
  const double w = cyl.patch_half_width_m, reach = cyl.radius_m + half_size_m;
  double sum_w = 0, sum_wd = 0;
  for (const std::uint32_t i : cyl.candidates) {
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
    const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    const double psi = patch_weight((tx0 * X + ty0 * Y) / w).value;
    sum_w += psi;
    sum_wd += psi * (reach - (nx0 * X + ny0 * Y));
  }
  const double mean = sum_w > 0 ? sum_wd / sum_w : 0.0;  // δ̄
  if (!(mean > 0)) return;
  const double scale = cyl.patch_stiffness_Pa * mean / sum_w;
  for (const std::uint32_t i : cyl.candidates) {
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
    const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    const PatchWeight psi = patch_weight((tx0 * X + ty0 * Y) / w);
    if (psi.value == 0.0 && psi.slope == 0.0) continue;
    const double excess = reach - (nx0 * X + ny0 * Y) - mean;  // δ_i − δ̄
    const double fn = scale * psi.value, ft = -scale * excess * psi.slope / w;
    const double fx = fn * nx0 + ft * tx0, fy = fn * ny0 + ft * ty0;
    ++cyl.contacts;
    out.touched.push_back(i);
    out.ext_fx[i] += fx;
    out.ext_fy[i] += fy;
    cyl.force_x_N_per_m -= fx;
    cyl.force_y_N_per_m -= fy;
  }
  cyl.contact_energy_J_per_m = 0.5 * cyl.patch_stiffness_Pa * mean * mean;
}

/// The Winkler pad or the automaton penalty on each candidate the cylinder overlaps (a disc of
/// radius d/2). Friction: an incremental tangential force (N/m) of the law's tangential
/// stiffness k_t, capped at μ·F_n; it stores f_t²/(2·k_t), and its slip beyond the spring
/// dissipates |f_t|·|f_trial − f_t|/k_t (docs/theory/plastic-dissipation.md §4).
template <bool Rotation>
void push_automata(RigidCylinder& cyl, const AutomatonArrays& a,
                   const std::vector<KernelMaterial>& materials, double half, double S, double mu,
                   double cvx, double cvy, double dt, const CylinderPush& out) {
  const bool pad = cyl.law == CylinderContactLaw::WinklerPad;
  for (std::size_t c = 0; c < cyl.candidates.size(); ++c) {
    const std::uint32_t i = cyl.candidates[c];
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m;
    const double Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    const double dist = std::sqrt(X * X + Y * Y);
    const double overlap = cyl.radius_m + half - dist;
    if (overlap <= 0) {
      cyl.candidate_tau[c] = 0.0;
      continue;
    }
    ++cyl.contacts;
    const KernelMaterial& mi = materials[a.material[i]];
    double fn, k_t, stored;
    if (pad) {
      // The pad on the automaton's face (load-points.md §4): C1 in the penetration.
      const PadFaceResponse r =
          pad_face_response(overlap, cyl.face_length_m, cyl.radius_m, cyl.pad_stiffness_Pa_per_m);
      fn = r.force_N_per_m;
      k_t = r.stiffness_Pa;  // the pad as stiff in shear as in compression (friction only)
      stored = r.energy_J_per_m;
    } else {
      // The face of the automaton compressed over its half size against a rigid body.
      const PenaltyLaw law{mi.contact_modulus_Pa, mi.shear_modulus_Pa, half};
      const ContactTraction t = penalty_contact(law, -overlap, 0.0, 0.0, 0.0, S);
      fn = -S * t.sigma_Pa;
      k_t = S * law.tangent_modulus_Pa / law.length_m;
      stored = normal_energy(law, t.sigma_Pa, S);
    }
    const double nx = X / dist, ny = Y / dist;  // from the cylinder to the automaton
    double ft = 0;
    if (mu > 0) {
      const double vt = -(a.vx[i] - cvx) * ny + (a.vy[i] - cvy) * nx - a.omega[i] * half;
      const double trial = cyl.candidate_tau[c] - k_t * vt * dt;
      ft = std::clamp(trial, -mu * fn, mu * fn);
      if (ft != trial) out.slip_work_J_per_m += std::abs(ft) * std::abs(trial - ft) / k_t;
      cyl.candidate_tau[c] = ft;
      stored += 0.5 * ft * ft / k_t;  // the tangential spring
    }
    const double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
    out.touched.push_back(i);
    out.ext_fx[i] += fx;
    out.ext_fy[i] += fy;
    if constexpr (Rotation) out.ext_torque[i] += -half * ft;
    cyl.force_x_N_per_m -= fx;
    cyl.force_y_N_per_m -= fy;
    cyl.contact_energy_J_per_m += stored;
  }
}

}  // namespace

template <bool Rotation>
void push_cylinders(std::vector<RigidCylinder>& cylinders, const AutomatonArrays& a,
                    const std::vector<KernelMaterial>& materials, double size_m, double S,
                    double mu, double lf, double dt, const CylinderPush& out) {
  const double half = 0.5 * size_m;
  // Only the automata touched last step carry a force to clear.
  for (const std::uint32_t i : out.touched) out.ext_fx[i] = out.ext_fy[i] = out.ext_torque[i] = 0.0;
  out.touched.clear();
  for (auto& cyl : cylinders) {
    const double old_fx = cyl.force_x_N_per_m, old_fy = cyl.force_y_N_per_m;
    cyl.force_x_N_per_m = cyl.force_y_N_per_m = cyl.contact_energy_J_per_m = 0.0;
    cyl.contacts = 0;
    const double cvx = cyl.velocity_x_m_per_s * lf, cvy = cyl.velocity_y_m_per_s * lf;
    if (cyl.law == CylinderContactLaw::LoadPatch)
      push_with_load_patch(cyl, a, half, out);
    else
      push_automata<Rotation>(cyl, a, materials, half, S, mu, cvx, cvy, dt, out);
    // Work the cylinder did on the automata over this step (trapezoid in the force).
    out.external_work_J_per_m -=
        0.5 * ((old_fx + cyl.force_x_N_per_m) * cvx + (old_fy + cyl.force_y_N_per_m) * cvy) * dt;
  }
  // In id order, once each (two cylinders may touch one automaton).
  std::sort(out.touched.begin(), out.touched.end());
  out.touched.erase(std::unique(out.touched.begin(), out.touched.end()), out.touched.end());
}

template void push_cylinders<false>(std::vector<RigidCylinder>&, const AutomatonArrays&,
                                    const std::vector<KernelMaterial>&, double, double, double,
                                    double, double, const CylinderPush&);
template void push_cylinders<true>(std::vector<RigidCylinder>&, const AutomatonArrays&,
                                   const std::vector<KernelMaterial>&, double, double, double,
                                   double, double, const CylinderPush&);

}  // namespace cermet::mca::stages
