// Two sweeps point by point (compare_parts.hpp).
#include "study/compare_parts.hpp"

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
std::string change_of(const Judgement& j) {
  if (!j.interval.defined) return "not resolved";
  if (j.interval.high < 1.0) return j.bound == "lower" ? "not resolved" : "lower";
  if (j.interval.low > 1.0) return j.bound == "upper" ? "not resolved" : "higher";
  return "not resolved";
}

std::string mean_text(const PointSample& s) {
  char buf[96];
  const Interval i = mean_interval(s.sample);
  if (i.defined)
    std::snprintf(buf, sizeof buf, "%.3g [%.3g, %.3g] (%ld)", s.sample.mean, i.low, i.high,
                  s.sample.n);
  else
    std::snprintf(buf, sizeof buf, "%.3g (%ld)", s.sample.mean, s.sample.n);
  return std::string(buf) + (s.lower_bounds > 0 ? " >=" : "");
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
                  {"change", change_of(j)}};
      if (!j.bound.empty()) row["bound"] = j.bound;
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
     << " with its log-delta 95 % interval (docs/theory/statistics.md §2): a change is resolved "
        "only when that interval lies wholly below or above 1. `>=` marks lower bounds "
        "(specimens that had not failed by the angle limit).\n\n"
     << "| " << c["key"].get<std::string>() << " | metric | " << ref << " | " << chg
     << " | ratio [95 % CI] | change |\n|---|---|---|---|---|---|\n";
  for (const auto& r : c["rows"]) {
    char ratio[96] = "-";
    if (!r["ratio_ci95"].is_null())
      std::snprintf(ratio, sizeof ratio, "%.3g [%.3g, %.3g]", r["ratio"].get<double>(),
                    r["ratio_ci95"][0].get<double>(), r["ratio_ci95"][1].get<double>());
    else if (!r["ratio"].is_null())
      std::snprintf(ratio, sizeof ratio, "%.3g", r["ratio"].get<double>());
    const std::string change = r["change"];
    os << "| " << r["value"].get<double>() << " | " << r["metric"].get<std::string>() << " | "
       << r["reference_text"].get<std::string>() << " | " << r["changed_text"].get<std::string>()
       << " | " << ratio << " | " << (change == "not resolved" ? change : "**" + change + "**")
       << " |\n";
  }
  return os.str();
}

}  // namespace cermet::study
