#pragma once
// What a three-point-bending run observes besides the mandrel's load and travel
// (docs/theory/load-points.md §3–§6): the specimen surface the cylinders touch, the beam's own
// deflection, the plastic work near the load points and in the span, broken bonds by cause, and
// the load curve's straightness and jumps.
#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mca/fracture_record.hpp"
#include "cermet/mca/model.hpp"

namespace cermet::mca {

/// Automata with no lattice pair toward +y (top = true) or −y: the specimen's surface facing a
/// cylinder above or below it. Sorted ids.
std::vector<std::uint32_t> exposed_surface(const Model& model, bool top);

/// The beam's own deflection (load-points.md §3): the mid-span neutral axis relative to the line
/// through the neutral axis above the two support contacts,
///   w = ½·(u_y(x_c − L/2) + u_y(x_c + L/2)) − u_y(x_c),
/// each u_y the mean over the automata of the neutral-axis row(s) within d of that x (reference
/// positions). Indentation and crushing at the cylinders, and the pads, do not enter it.
class BeamDeflectionGauge {
 public:
  BeamDeflectionGauge() = default;
  BeamDeflectionGauge(const Model& model, double x_mid_m, double span_m);
  double deflection_m(const Model& model) const;  ///< positive toward the supports' line

 private:
  std::vector<std::uint32_t> mid_, left_, right_;
};

/// Plastic work per unit thickness (Σ automata.plastic_work) of the automata whose centre lies
/// within `distance_m` of a cylinder's surface (|x − c| − R ≤ distance), and of the rest.
struct PlasticWorkSplit {
  double near_cylinders_J_per_m = 0;
  double span_J_per_m = 0;
  nlohmann::json to_json() const;
};
PlasticWorkSplit plastic_work_split(const Model& model, double distance_m);

/// Broken bonds by cause and pair type, and the automata that reached their ultimate strain,
/// counted incrementally from the solver's break record (load-points.md §6).
class BreakTally {
 public:
  /// Counts the events from where the last call stopped.
  void update(const Model& model, const std::vector<BreakEvent>& events);
  long bonds(BreakCause cause, int pair_type) const {
    return bonds_[std::size_t(cause)][std::size_t(pair_type)];
  }
  long total() const;
  long by_type(int pair_type) const;
  /// Automata failed at their ultimate strain, and those of them with a pair of interface or
  /// transition type (at a particle surface or in its graded zone).
  long failed_automata() const { return failed_; }
  long failed_at_interface() const { return failed_at_interface_; }
  nlohmann::json to_json() const;

 private:
  std::size_t seen_ = 0;
  std::array<std::array<long, 4>, 2> bonds_{};  // [cause][pair type]
  long failed_ = 0, failed_at_interface_ = 0;
  std::vector<std::uint32_t> failed_ids_;  // sorted: an automaton counts once
};

/// Least squares y = slope·x + intercept over the points, with R² (1 − SS_res/SS_tot).
struct StraightLine {
  double slope = 0, intercept = 0, r_squared = 0;
  std::size_t points = 0;
};
std::optional<StraightLine> fit_straight_line(const std::vector<std::pair<double, double>>& xy);

/// Largest jump of a sampled curve (load-points.md §5): the change over one sample interval
/// beyond the mean of the changes over its two neighbours,
///   J_k = |Δy_k − ½(Δy_{k−1} + Δy_{k+1})|,  Δy_k = y_{k+1} − y_k,
/// which is the step for a discontinuity, at most h·|Δslope|/2 for a kink and O(h³·y''') for a
/// smooth curve (h the sample interval). Over the points with
/// x in [x_from, x_to]; returns (largest J, x at the start of its interval).
std::pair<double, double> largest_jump(const std::vector<std::pair<double, double>>& xy,
                                       double x_from, double x_to);

}  // namespace cermet::mca
