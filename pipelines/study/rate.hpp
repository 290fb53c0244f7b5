#pragma once
// Rate evidence (docs/theory/loading-rate.md): is a mandrel speed slow enough that the bending
// metrics are those of the quasi-static test? One scene at several speeds (the slowest is the
// reference) times the other varied keys ("groups": start mode, interface strength, ...); each
// metric's change from the slowest speed is compared with the spread over structure seeds, measured
// at the fastest (cheapest) speed. A change inside the spread is "not resolved": the speed is
// acceptable for that metric. The study speed is the fastest speed acceptable for every metric
// of every group.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/plan.hpp"

namespace cermet::study {

/// The metrics whose rate dependence decides the speed (result columns of table.hpp).
const std::vector<std::string>& rate_metrics();

/// Per-run rate diagnostics read from a run's summary: the kinetic-to-external-work ratio at the
/// load peak and the straight-line fit of the load over 0.1–1° (null where a run lacks them).
struct RateDiagnostic {
  std::string name;
  std::string pointer;  ///< JSON pointer into a run's summary
};
const std::vector<RateDiagnostic>& rate_diagnostics();

/// A record's value of a rate diagnostic (null when absent).
nlohmann::json diagnostic_value(const nlohmann::json& record, const std::string& name);

/// Spread of one metric over seeds: the sample standard deviation and the half-width of the 95 %
/// confidence interval of the mean (Student t with n − 1 degrees of freedom, study/statistics.hpp);
/// null for n < 2.
nlohmann::json seed_spread(const std::vector<double>& values);

/// The evaluation. `axes[0]` is the speed axis (bending.velocity_m_per_s); `records` follow the
/// plan order (speed outermost, one seed per point). `spread_records` are the extra seeds at the
/// fastest speed, group by group in the same group order, `extra_seeds` per group; the fastest
/// speed's own run is counted with them. `tolerance` (relative) decides where no spread exists.
nlohmann::json evaluate_rate(const std::vector<Axis>& axes,
                             const std::vector<nlohmann::json>& records,
                             const std::vector<nlohmann::json>& spread_records,
                             std::size_t extra_seeds, double tolerance);

/// rate.csv: one row per (speed, group): the metrics, their change from the slowest speed, the
/// spread and whether the change is resolved, plus the diagnostics.
std::string rate_csv(const std::vector<Axis>& axes, const nlohmann::json& evaluation);

/// One line naming the chosen speed (or saying that only the slowest speed is acceptable).
std::string rate_verdict(const nlohmann::json& evaluation);

}  // namespace cermet::study
