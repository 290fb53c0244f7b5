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

/// Plastic work per unit thickness (Σ automata.plastic_work, load-points.md §5) of the automata
/// whose centre lies within `distance` of a cylinder's surface (|x − c| − R ≤ distance, current
/// positions), split into the mandrel's and the supports', and of the rest (the span). Beside it,
/// the mandrel region's mirror image through the specimen's mid-height: in bending alone the
/// top fibres under the mandrel yield as the bottom fibres do, so the excess of the mandrel
/// region over its mirror is what the load point adds.
struct PlasticWorkSplit {
  double near_mandrel_J_per_m = 0, near_supports_J_per_m = 0, span_J_per_m = 0;
  double mirror_of_near_mandrel_J_per_m = 0;  ///< part of span_J_per_m
  double near_cylinders_J_per_m() const { return near_mandrel_J_per_m + near_supports_J_per_m; }
  nlohmann::json to_json() const;
};
class PlasticWorkGauge {
 public:
  PlasticWorkGauge() = default;
  /// `mandrel` indexes model.cylinders; y_mid is the specimen's mid-height (reference).
  PlasticWorkGauge(std::size_t mandrel, double y_mid_m, double distance_m)
      : mandrel_(mandrel), y_mid_m_(y_mid_m), distance_m_(distance_m) {}
  PlasticWorkSplit measure(const Model& model) const;
  double distance_m() const { return distance_m_; }

 private:
  std::size_t mandrel_ = 0;
  double y_mid_m_ = 0, distance_m_ = 0;
};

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
  /// Drucker–Prager breaks of interface bonds over all broken bonds: interfacial fracture is
  /// debonding (0 without breaks).
  double interface_share() const;
  /// Interface-type breaks of either cause over all broken bonds (the former interface share).
  double interface_share_all_causes() const;
  nlohmann::json to_json() const;
  /// Saves or loads the counts (state_stream.hpp, for a checkpoint).
  template <class Stream>
  void checkpoint_state(Stream& s) {
    s.io(seen_);
    s.io(bonds_);
    s.io(failed_);
    s.io(failed_at_interface_);
    s.io(failed_ids_);
  }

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
