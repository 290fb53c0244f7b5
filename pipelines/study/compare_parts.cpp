// Two sweeps point by point (compare_parts.hpp).
#include "study/compare_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace cermet::study {

namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

/// "resolved" when the ratio's interval excludes 1, else "not resolved"; a ratio that is only a
/// bound of the true one is resolved only on the side it bounds (judge_ratio's rule).
std::string change_of(const Interval& i, const std::string& bound = "") {
  if (!i.defined) return "not resolved";
  if (i.high < 1.0) return bound == "lower" ? "not resolved" : "lower";
  if (i.low > 1.0) return bound == "upper" ? "not resolved" : "higher";
  return "not resolved";
}

/// The study tables' shares (interface_share, interface_share_all_causes, ..._share).
bool is_share(const std::string& metric) { return metric.find("_share") != std::string::npos; }

std::string mean_text(const PointSample& s) {
  char buf[96];
  Interval i = mean_interval(s.sample);
  if (is_share(s.metric)) i = clipped(i, 0.0, 1.0);  // as the claims show it (judge_share)
  if (i.defined)
    std::snprintf(buf, sizeof buf, "%.3g [%.3g, %.3g] (%ld)", s.sample.mean, i.low, i.high,
                  s.sample.n);
  else
    std::snprintf(buf, sizeof buf, "%.3g (%ld)", s.sample.mean, s.sample.n);
  return std::string(buf) + (s.lower_bounds > 0 ? " >=" : "");
}

/// The ratio changed/reference seed by seed over the seeds both samples have (statistics.hpp,
/// paired_ratio). None when either side holds a lower bound: a bound paired with a value bounds
/// nothing on its own, and the unpaired rule (judge_ratio) already says what the bounds allow.
PairedRatio paired_change(const PointSample& changed, const PointSample& reference) {
  if (changed.lower_bounds > 0 || reference.lower_bounds > 0) return {};
  std::vector<double> a, b;
  for (std::size_t k = 0; k < changed.seeds.size(); ++k) {
    const auto it = std::find(reference.seeds.begin(), reference.seeds.end(), changed.seeds[k]);
    if (it == reference.seeds.end()) continue;
    a.push_back(changed.values[k]);
    b.push_back(reference.values[std::size_t(it - reference.seeds.begin())]);
  }
  return paired_ratio(a, b);
}

std::string ratio_text(const json& ratio, const json& interval) {
  char buf[96] = "-";
  if (!interval.is_null())
    std::snprintf(buf, sizeof buf, "%.3g [%.3g, %.3g]", ratio.get<double>(),
                  interval[0].get<double>(), interval[1].get<double>());
  else if (!ratio.is_null())
    std::snprintf(buf, sizeof buf, "%.3g", ratio.get<double>());
  return buf;
}

}  // namespace

const std::vector<std::string>& default_comparison_metrics() {
  static const std::vector<std::string> m = {"strength_normalized", "critical_angle_deg",
                                             "fracture_energy_normalized_deg", "interface_share"};
  return m;
}

json compare_parts(const Parts& parts, const std::string& reference, const std::string& changed,
                   const std::string& key, const std::vector<std::string>& metrics) {
  json out = {
      {"reference", reference}, {"changed", changed}, {"key", key}, {"rows", json::array()}};
  const auto ref_it = parts.find(reference), chg_it = parts.find(changed);
  if (ref_it == parts.end() || chg_it == parts.end()) return out;
  const auto changed_values = chg_it->second.distinct_numbers(key);
  for (const auto& [value, text] : ref_it->second.distinct_numbers(key)) {
    bool in_both = false;
    for (const auto& cv : changed_values) in_both = in_both || cv.first == value;
    if (!in_both) continue;
    const Point point = {{key, text}};
    for (const auto& metric : metrics) {
      const PointSample a = sample_at(parts, reference, point, metric);
      const PointSample b = sample_at(parts, changed, point, metric);
      const Judgement j = judge_ratio(b, a, -kInf, kInf);
      json row = {{"value", value},
                  {"metric", metric},
                  {"reference_mean", number_or_null(a.sample.mean)},
                  {"reference_text", mean_text(a)},
                  {"changed_mean", number_or_null(b.sample.mean)},
                  {"changed_text", mean_text(b)},
                  {"ratio", number_or_null(j.value)},
                  {"ratio_ci95", j.interval.defined ? json::array({j.interval.low, j.interval.high})
                                                    : json(nullptr)},
                  {"change", change_of(j.interval, j.bound)},
                  {"judged_by", "unpaired"}};
      if (!j.bound.empty()) row["bound"] = j.bound;
      // The same seed is the same structure in both sweeps (the phase map does not depend on
      // the automaton size, speed or time step): the paired ratio then judges the change.
      const PairedRatio p = paired_change(b, a);
      row["paired_seeds"] = p.n;
      row["paired_ratio"] = number_or_null(p.value);
      row["paired_ratio_ci95"] =
          p.interval.defined ? json::array({p.interval.low, p.interval.high}) : json(nullptr);
      if (p.interval.defined) {
        row["change"] = change_of(p.interval);
        row["judged_by"] = "paired";
      }
      out["rows"].push_back(row);
    }
  }
  return out;
}

std::string comparison_markdown(const json& c) {
  std::ostringstream os;
  const std::string ref = c["reference"], chg = c["changed"];
  os << "# " << chg << " against " << ref << "\n\n"
     << "Means with 95 % intervals over seeds (n); the ratio " << chg << " / " << ref
     << " of the means with its log-delta 95 % interval, and the paired ratio: the geometric "
        "mean of the per-seed ratios over the seeds both sweeps ran, with the Student-t interval "
        "of their logarithms (docs/theory/statistics.md §2). The same seed is the same structure "
        "in both, so the paired ratio, when it has an interval, decides the change; otherwise the "
        "ratio of the means does. A change is resolved only when the interval that decides lies "
        "wholly below or above 1. `>=` marks lower bounds (specimens that had not failed by the "
        "angle limit); a point with lower bounds is not paired.\n\n"
     << "| " << c["key"].get<std::string>() << " | metric | " << ref << " | " << chg
     << " | ratio of means [95 % CI] | paired ratio [95 % CI] (seeds) | change |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : c["rows"]) {
    const std::string change = r["change"];
    const bool paired = r.value("judged_by", "") == "paired";
    std::string paired_text = "-";
    if (r.contains("paired_ratio") && !r["paired_ratio"].is_null())
      paired_text = ratio_text(r["paired_ratio"], r["paired_ratio_ci95"]) + " (" +
                    std::to_string(r["paired_seeds"].get<long>()) + ")";
    os << "| " << r["value"].get<double>() << " | " << r["metric"].get<std::string>() << " | "
       << r["reference_text"].get<std::string>() << " | " << r["changed_text"].get<std::string>()
       << " | " << ratio_text(r["ratio"], r["ratio_ci95"]) << " | " << paired_text << " | "
       << (change == "not resolved" ? change : "**" + change + "**") << (paired ? " (paired)" : "")
       << " |\n";
  }
  return os.str();
}

}  // namespace cermet::study
