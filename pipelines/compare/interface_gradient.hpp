#pragma once
// One interface-gradient operator for both solvers (paper Fig. 8: wide graded zones lower the
// stress gradient at the interface 2–3×). Each solver also reports its own metric (MCA: discrete
// differences between linked automata, mca/solver/src/interface_metrics.cpp; FE: one-sided
// normal derivatives at particle pixel edges, fe_verify postprocess), but those are different
// operators on different discretisations, so their values cannot be set side by side. Here the
// MCA's operator is applied to both fields at the same points: for every pair of neighbouring
// automata (reference distance ≤ 1.1·d) across a particle surface (one with c = 1, the other
// c < 1) inside the central region,
//     g = |σ_int(j) − σ_int(i)| / |x_j − x_i|,
// with σ_int the MCA automaton value, or the FE field sampled at the two automaton centres.
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/fields.hpp"

namespace cermet::compare {

struct GradientRegion {
  double x_min_m = -1e300, x_max_m = 1e300;
  std::vector<Cylinder> excluded;  ///< discs (cylinder radius + clearance) left out
  double clearance_m = 0;
  bool contains(double x, double y) const;
};

/// The neighbour pairs (i, j), i the particle automaton, across particle surfaces in `region`.
std::vector<std::array<std::size_t, 2>> interface_pairs(const PointField& positions,
                                                        const std::vector<double>& tic_fraction,
                                                        double automaton_size_m,
                                                        const GradientRegion& region);

/// count, median, mean, q25, q75, max of the pair gradients of `sigma_int_MPa` (MPa/μm).
nlohmann::json pair_gradient_statistics(const PointField& positions,
                                        const std::vector<double>& sigma_int_MPa,
                                        const std::vector<std::array<std::size_t, 2>>& pairs);

/// Quartile summary of a sample: count, median, mean, q25, q75, max (count 0 when empty).
nlohmann::json quartiles(std::vector<double> values);

}  // namespace cermet::compare
