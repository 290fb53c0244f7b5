#pragma once
// The rigid cylinders of a bending test (docs/theory/load-points.md): their prescribed motion,
// and the forces between each cylinder and the automata it touches, by its contact law
// (cylinder_contact.hpp): the load patch, the Winkler pad, or the automaton penalty (the one
// penalty law, penalty_contact.hpp, with the automaton's own moduli over its half size).
#include <cstdint>
#include <vector>

#include "cermet/mca/kernel_material.hpp"
#include "cermet/mca/rigid_body.hpp"
#include "cermet/mca/state.hpp"

namespace cermet::mca::stages {

/// Moves the cylinders by their velocity at load factor λ over Δt; returns the largest move.
double move_cylinders(std::vector<RigidCylinder>& cylinders, double load_factor, double dt_s);

/// The forces the cylinders exert on the automata, accumulated in ext_* (per automaton) and
/// listed in touched (each automaton once, in id order); the cylinders' own forces, contact
/// counts and stored energies. Adds the work the cylinders did over the step (trapezoid in the
/// force) to external_work_J_per_m and the slip work of their friction to slip_work_J_per_m.
struct CylinderPush {
  std::vector<double>&ext_fx, &ext_fy, &ext_torque;
  std::vector<std::uint32_t>& touched;
  double& external_work_J_per_m;
  double& slip_work_J_per_m;
};
template <bool Rotation>
void push_cylinders(std::vector<RigidCylinder>& cylinders, const AutomatonArrays& automata,
                    const std::vector<KernelMaterial>& materials, double size_m,
                    double contact_length_m, double friction, double load_factor, double dt_s,
                    const CylinderPush& out);

}  // namespace cermet::mca::stages
