#pragma once
// The neighbour lists of the contact stages, rebuilt when something moved more than half the
// skin since the last build (or bonds broke): each cylinder's candidate automata and the
// cell-list contacts between automata that were never lattice neighbours. Both keep the
// tangential history of the contacts that persist, and both are in id order, so the forces do
// not depend on when a list was rebuilt.
#include "cermet/mca/rigid_body.hpp"
#include "cermet/mca/state.hpp"

namespace cermet::mca::stages {

/// The automata the cylinder can touch before the next rebuild: within R + d/2 + skin of its
/// centre (a load patch: within its half-width plus the skin along its tangent), among its
/// surface list when it has one.
void update_cylinder_candidates(RigidCylinder& cylinder, const AutomatonArrays& automata,
                                double size_m, double skin_m);

/// The pairs of automata closer than reach_m that are not lattice neighbours (lattice neighbours
/// interact through their pair, linked or not), sorted by (i, j), with the adjacency of each
/// automaton; their tangential history from `old` where they were contacts before.
ContactArrays find_contacts(const AutomatonArrays& automata, const PairArrays& pairs,
                            const ContactArrays& old, double reach_m);

}  // namespace cermet::mca::stages
