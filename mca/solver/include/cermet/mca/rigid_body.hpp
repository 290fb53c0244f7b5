#pragma once
// Rigid cylinders (three-point-bending supports and mandrel) that push automata through a contact
// law (cylinder_contact.hpp, docs/theory/load-points.md). A cylinder moves with a prescribed
// velocity; the solver records the force the automata exert on it.
#include <cstdint>
#include <string>
#include <vector>

#include "cermet/mca/cylinder_contact.hpp"

namespace cermet::mca {

struct RigidCylinder {
  std::string name;
  double centre_x_m = 0, centre_y_m = 0;
  double radius_m = 0;
  double velocity_x_m_per_s = 0, velocity_y_m_per_s = 0;  ///< at full load (times the ramp)
  CylinderContactLaw law = CylinderContactLaw::AutomatonPenalty;
  double pad_stiffness_Pa_per_m = 0;   ///< k_w of the Winkler pad (WinklerPad)
  double face_length_m = 0;            ///< ℓ: surface length each automaton carries (WinklerPad)
  double patch_half_width_m = 0;       ///< w (LoadPatch)
  double patch_stiffness_Pa = 0;       ///< K: patch force per unit thickness per penetration
  double inward_x = 0, inward_y = -1;  ///< n₀: from the cylinder into the specimen (LoadPatch)
  /// The automata the cylinder may touch (sorted ids): the specimen surface facing it. Empty:
  /// every automaton (the automaton-penalty rule).
  std::vector<std::uint32_t> surface;
  // Results, per unit thickness: force exerted by the automata on the cylinder (N/m), its
  // travel since the start (m), and the stored penalty energy (J/m).
  double force_x_N_per_m = 0, force_y_N_per_m = 0;
  double travel_m = 0;
  double contact_energy_J_per_m = 0;
  int contacts = 0;  ///< automata touching it now
  // Automata close enough to touch it before the next candidate update, and their friction history.
  std::vector<std::uint32_t> candidates;
  std::vector<double> candidate_tau;
};

}  // namespace cermet::mca
