#pragma once
// Bonds that break and the contacts of automata (docs/theory/fracture.md §1–§3): the one
// break_bond, the pairs the bond kernel flags (a bond breaking now, or an unlinked pair in
// compression-only contact), and the cell-list contacts between automata that were never lattice
// neighbours. All use the one penalty law (penalty_contact.hpp).
#include <cstdint>
#include <vector>

#include "cermet/mca/fracture_record.hpp"
#include "cermet/mca/kernel_material.hpp"
#include "cermet/mca/state.hpp"
#include "lattice_kernels.hpp"
#include "penalty_contact.hpp"

namespace cermet::mca::stages {

inline double harmonic_mean(double a, double b) { return 2.0 * a * b / (a + b); }

/// The penalty law of two automata in contact over the length L (a broken lattice pair: its
/// contact distance r0; a cell-list contact: d).
inline PenaltyLaw automaton_contact_law(const KernelMaterial& mi, const KernelMaterial& mj,
                                        double length_m) {
  return {harmonic_mean(mi.contact_modulus_Pa, mj.contact_modulus_Pa),
          2.0 * harmonic_mean(mi.shear_modulus_Pa, mj.shear_modulus_Pa), length_m};
}

/// Unlinks bond k and returns its record (time, pair, automata, type, cause, σ and τ at the
/// moment). The pair keeps the unstressed contact distance at which the compressed bond would
/// carry its normal force as a contact, so that breaking does not release a compressed face.
BreakEvent break_bond(PairArrays& pairs, const std::vector<KernelMaterial>& materials,
                      const std::uint16_t* material, std::uint32_t k, BreakCause cause,
                      double time_s);

/// What the bond kernel's flagged pairs read and write.
struct FlaggedPairContext {
  PairArrays& pairs;
  const AutomatonArrays& automata;
  const std::vector<KernelMaterial>& materials;
  MotionView motion;        ///< the step's relative motion (the slip of a bond breaking now)
  double break_time_s;      ///< t + Δt
  double friction;          ///< μ (0: frictionless)
  bool contact;             ///< effects.contact: unlinked pairs push back in compression
  double contact_length_m;  ///< S
};

/// Pair k, flagged by the bond kernel: a linked bond breaks now (record appended to events),
/// then, as for every unlinked pair, the compression-only contact from the geometry (the q's are
/// frozen once unlinked): σ, τ, the slip work, forces and torques.
template <bool Rotation>
void finish_flagged_pair(const FlaggedPairContext& c, std::size_t k,
                         std::vector<BreakEvent>& events);

/// Forces of the cell-list contacts (automata closer than d that were never lattice
/// neighbours), with their tangential history and stored energy; the slip work is added to
/// slip_work_J_per_m in contact order.
template <bool Rotation>
void cell_list_contact_forces(ContactArrays& contacts, const AutomatonArrays& automata,
                              const std::vector<KernelMaterial>& materials, double size_m,
                              double friction, double contact_length_m, double& slip_work_J_per_m);

}  // namespace cermet::mca::stages
