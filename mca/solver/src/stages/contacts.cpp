// Breaking bonds and automaton contacts (contacts.hpp).
#include "contacts.hpp"

#include <algorithm>
#include <cmath>

namespace cermet::mca::stages {

BreakEvent break_bond(PairArrays& p, const std::vector<KernelMaterial>& materials,
                      const std::uint16_t* material, std::uint32_t k, BreakCause cause,
                      double time_s) {
  BreakEvent ev;
  ev.time_s = time_s;
  ev.pair = k;
  ev.i = p.i[k];
  ev.j = p.j[k];
  ev.type = p.type[k];
  ev.cause = cause;
  ev.sigma_Pa = p.sigma[k];
  ev.tau_Pa = p.tau[k];
  p.state[k] = std::uint8_t(PairState::Unlinked);
  const KernelMaterial& mi = materials[material[ev.i]];
  const KernelMaterial& mj = materials[material[ev.j]];
  const double mc = harmonic_mean(mi.contact_modulus_Pa, mj.contact_modulus_Pa);
  // Unstressed contact distance such that a compressed bond keeps its normal force.
  p.contact_gap_m[k] = (p.q_i[k] + p.q_j[k]) / (1.0 + std::min(p.sigma[k], 0.0) / mc);
  return ev;
}

template <bool Rotation>
void finish_flagged_pair(const FlaggedPairContext& c, std::size_t k,
                         std::vector<BreakEvent>& events) {
  PairArrays& p = c.pairs;
  const AutomatonArrays& a = c.automata;
  const std::uint32_t i = p.i[k], j = p.j[k];
  if (p.state[k] == std::uint8_t(PairState::Linked)) {
    // The bond breaks (Drucker–Prager at its contact point, docs/theory/fracture.md §1).
    events.push_back(break_bond(p, c.materials, a.material.data(), std::uint32_t(k),
                                BreakCause::DruckerPrager, c.break_time_s));
    // The pair update wrote the slip of unlinked pairs only.
    if (c.friction > 0) p.dl[k] = step_slip<Rotation>(c.motion, std::uint32_t(k), i, j);
  }
  const double S = c.contact_length_m;
  ContactTraction t;
  if (c.contact) {
    const double Dx = (a.ref_x[j] - a.ref_x[i]) + (a.ux[j] - a.ux[i]);
    const double Dy = (a.ref_y[j] - a.ref_y[i]) + (a.uy[j] - a.uy[i]);
    const double dist = std::sqrt(Dx * Dx + Dy * Dy);
    const double r0 = p.contact_gap_m[k];
    const PenaltyLaw law =
        automaton_contact_law(c.materials[a.material[i]], c.materials[a.material[j]], r0);
    t = penalty_contact(law, dist - r0, p.tau[k], p.dl[k], c.friction, S);
    p.slip_work[k] += t.slip_work_J_per_m;
  }
  p.sigma[k] = t.sigma_Pa;
  p.tau[k] = t.tau_Pa;
  const double nx = p.nx[k], ny = p.ny[k];
  p.fx[k] = S * (t.sigma_Pa * nx - t.tau_Pa * ny);
  p.fy[k] = S * (t.sigma_Pa * ny + t.tau_Pa * nx);
  if constexpr (Rotation) {
    p.torque_i[k] = p.q_i[k] * S * t.tau_Pa;
    p.torque_j[k] = p.q_j[k] * S * t.tau_Pa;
  }
}

template <bool Rotation>
void cell_list_contact_forces(ContactArrays& ct, const AutomatonArrays& a,
                              const std::vector<KernelMaterial>& materials, double d, double mu,
                              double S, double& slip_work_J_per_m) {
  for (std::size_t c = 0; c < ct.size(); ++c) {
    const std::uint32_t i = ct.i[c], j = ct.j[c];
    const double Dx = (a.ref_x[j] - a.ref_x[i]) + (a.ux[j] - a.ux[i]);
    const double Dy = (a.ref_y[j] - a.ref_y[i]) + (a.uy[j] - a.uy[i]);
    const double dist = std::sqrt(Dx * Dx + Dy * Dy);
    ct.fx[c] = ct.fy[c] = ct.torque[c] = ct.energy[c] = 0.0;
    if (dist >= d) {
      ct.tau[c] = 0.0;
      continue;
    }
    const PenaltyLaw law =
        automaton_contact_law(materials[a.material[i]], materials[a.material[j]], d);
    const double nx = Dx / dist, ny = Dy / dist;
    double dl = 0;
    if (mu > 0) {
      dl = -(a.dx_step[j] - a.dx_step[i]) * ny + (a.dy_step[j] - a.dy_step[i]) * nx;
      if constexpr (Rotation) dl -= 0.5 * dist * (a.dtheta_step[i] + a.dtheta_step[j]);
    }
    const ContactTraction t = penalty_contact(law, dist - d, ct.tau[c], dl, mu, S);
    if (mu > 0) {
      // Slip work and the tangential spring's energy (docs/theory/plastic-dissipation.md §4).
      slip_work_J_per_m += t.slip_work_J_per_m;
      ct.energy[c] = tangent_energy(law, t.tau_Pa, S);
    }
    ct.tau[c] = t.tau_Pa;
    ct.fx[c] = S * (t.sigma_Pa * nx - t.tau_Pa * ny);
    ct.fy[c] = S * (t.sigma_Pa * ny + t.tau_Pa * nx);
    ct.torque[c] = 0.5 * dist * S * t.tau_Pa;
    ct.energy[c] += normal_energy(law, t.sigma_Pa, S);
  }
}

template void finish_flagged_pair<false>(const FlaggedPairContext&, std::size_t,
                                         std::vector<BreakEvent>&);
template void finish_flagged_pair<true>(const FlaggedPairContext&, std::size_t,
                                        std::vector<BreakEvent>&);
template void cell_list_contact_forces<false>(ContactArrays&, const AutomatonArrays&,
                                              const std::vector<KernelMaterial>&, double, double,
                                              double, double&);
template void cell_list_contact_forces<true>(ContactArrays&, const AutomatonArrays&,
                                             const std::vector<KernelMaterial>&, double, double,
                                             double, double&);

}  // namespace cermet::mca::stages
