#include "study/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "study/statistics.hpp"

namespace cermet::study {

namespace {

using nlohmann::json;

bool is_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

double mean_of(const json& row, const std::string& metric) {
  const json& m = row.at("metrics").at(metric);
  return m.contains("mean") && is_number(m["mean"]) ? m["mean"].get<double>() : NAN;
}

}  // namespace

const std::vector<ResultColumn>& result_columns() {
  static const std::vector<ResultColumn> columns = {
      {"strength_normalized", "/results/strength_normalized"},
      {"strength_MPa", "/results/strength_MPa"},
      {"critical_angle_deg", "/results/critical_angle_deg"},
      {"fracture_energy_normalized_deg", "/results/fracture_energy_normalized_deg"},
      {"angle_at_peak_deg", "/results/angle_at_peak_deg"},
      {"specimen_failed", "/results/failed"},
      {"failure_angle_deg", "/results/failure_angle_deg"},
      {"final_angle_deg", "/results/final_angle_deg"},
      {"broken_binder", "/results/broken_bonds_at_failure/binder"},
      {"broken_tic", "/results/broken_bonds_at_failure/tic"},
      {"broken_interface", "/results/broken_bonds_at_failure/interface"},
      {"broken_transition", "/results/broken_bonds_at_failure/transition"},
      {"broken_total", "/results/broken_bonds_total"},
      {"interface_share", "/results/interface_share"},
      // Break causes (docs/theory/load-points.md §6): interface_share counts Drucker-Prager
      // interface breaks; the interface bonds lost when a binder automaton reaches its ultimate
      // strain, and those automata, apart; the share of every interface-type break beside it.
      {"interface_share_all_causes", "/results/interface_share_all_causes"},
      {"broken_interface_drucker_prager",
       "/results/broken_bonds_by_cause/drucker_prager/interface"},
      {"broken_interface_ultimate_strain",
       "/results/broken_bonds_by_cause/ultimate_strain/interface"},
      {"ultimate_strain_failed_automata", "/results/ultimate_strain_failures/automata"},
      {"ultimate_strain_failed_at_interface",
       "/results/ultimate_strain_failures/automata_at_interface"},
      // The load points (load-points.md §3, §5): the beam's own initial slope beside the one by
      // mandrel travel, and the plastic work near the cylinders.
      {"initial_slope_by_beam_deflection_per_deg",
       "/results/initial_slope_by_beam_deflection_per_deg"},
      {"initial_stiffness_by_travel_N_per_m_per_um",
       "/results/initial_stiffness_N_per_m_per_um/by_mandrel_travel"},
      {"initial_stiffness_by_beam_N_per_m_per_um",
       "/results/initial_stiffness_N_per_m_per_um/by_beam_deflection"},
      {"plastic_near_cylinders_share_at_peak",
       "/results/plastic_work/at_peak/near_cylinders_share"},
      {"plastic_near_cylinders_share_at_failure",
       "/results/plastic_work/at_failure/near_cylinders_share"},
      {"kinetic_to_external_work_at_peak", "/results/kinetic_to_external_work_at_peak"},
      {"load_contact", "/results/load_contact/law"},
      {"fracture_mode", "/results/fracture_mode"},
      {"initial_slope_per_deg", "/results/initial_slope_per_deg"},
      {"hardening_slope_per_deg", "/results/hardening_slope_per_deg"},
      // Paper Fig. 8: the interface-gradient operator at the comparison angle (3.5 deg) — median
      // over the paths of each path's largest |d sigma_int / dn|, mean of the paths' means, and
      // how many paths (docs/theory/interface-gradient.md).
      {"gradient_path_max_median_MPa_per_um",
       "/results/comparison_state/interface_gradient/path_max_MPa_per_um/median"},
      {"gradient_path_mean_mean_MPa_per_um",
       "/results/comparison_state/interface_gradient/path_mean_MPa_per_um/mean"},
      {"gradient_paths", "/results/comparison_state/interface_gradient/paths"},
      // Nonzero: the specimen had cracked before the comparison angle (fracture on), and the
      // gradients above are those of a cracked state, not Fig. 8's pre-fracture one.
      {"gradient_broken_bonds", "/results/comparison_state/broken_bonds"},
      {"automata", "/model/automata"},
      {"steps", "/steps"},
      {"stop_reason", "/stop_reason"},
  };
  return columns;
}

const std::vector<std::string>& statistic_metrics() {
  static const std::vector<std::string> metrics = {"strength_normalized",
                                                   "critical_angle_deg",
                                                   "fracture_energy_normalized_deg",
                                                   "interface_share",
                                                   "interface_share_all_causes",
                                                   "ultimate_strain_failed_automata",
                                                   "initial_slope_by_beam_deflection_per_deg",
                                                   "plastic_near_cylinders_share_at_peak",
                                                   "kinetic_to_external_work_at_peak",
                                                   "broken_total",
                                                   "initial_slope_per_deg",
                                                   "hardening_slope_per_deg",
                                                   "gradient_path_max_median_MPa_per_um",
                                                   "gradient_path_mean_mean_MPa_per_um",
                                                   "final_angle_deg",
                                                   "specimen_failed",
                                                   "wall_time_s"};
  return metrics;
}

json summary_digest(const json& summary) {
  json d = json::object();
  for (const char* key :
       {"program", "version", "status", "wall_time_s", "threads", "stop_reason", "results", "model",
        "steps", "time_step_s", "simulated_time_us", "performance"})
    if (summary.contains(key)) d[key] = summary[key];
  return d;
}

json make_record(const PlannedRun& run, const std::string& status, bool reused, const json& summary,
                 const std::string& error) {
  json r = {{"index", run.index},
            {"run_dir", "runs/" + run.dir_name},
            {"values", run.values},
            {"seed", run.seed},
            {"status", status},
            {"reused", reused},
            {"summary", summary.is_null() ? json::object() : summary_digest(summary)}};
  if (!error.empty()) r["error"] = error;
  if (summary.is_object() && summary.contains("version")) r["version"] = summary["version"];
  return r;
}

json record_value(const json& record, const std::string& name) {
  const json& s = record.at("summary");
  std::string pointer = "/" + name;
  if (name == "wall_time_s") pointer = "/wall_time_s";
  for (const auto& c : result_columns())
    if (c.name == name) pointer = c.pointer;
  const json::json_pointer p(pointer);
  return s.contains(p) ? s.at(p) : json(nullptr);
}

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    const double x = v.get<double>();
    if (!std::isfinite(x)) return "";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return buf;
  }
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string sweep_csv(const std::vector<Axis>& axes, const std::vector<json>& records) {
  std::ostringstream os;
  os << "index";
  for (const auto& a : axes) os << "," << a.key;
  os << ",seed,status";
  for (const auto& c : result_columns()) os << "," << c.name;
  os << ",wall_time_s,run_dir\n";
  for (const auto& r : records) {
    os << r.at("index").get<long>();
    for (const auto& v : r.at("values")) os << "," << csv_cell(v);
    os << "," << r.at("seed").get<long>() << "," << csv_cell(r.at("status"));
    for (const auto& c : result_columns()) os << "," << csv_cell(record_value(r, c.name));
    os << "," << csv_cell(record_value(r, "wall_time_s")) << "," << csv_cell(r.at("run_dir"))
       << "\n";
  }
  return os.str();
}

json statistics(const std::vector<double>& values) {
  // One implementation of mean and spread: the sample of the statistics core, and its Student-t
  // interval of the mean (docs/theory/statistics.md §1, §4). Undefined (n < 2): null cells.
  const Sample s = sample_of(values);
  const Interval ci = mean_interval(s);
  const auto or_null = [&](double x) { return ci.defined ? json(x) : json(nullptr); };
  json out = {{"n", s.n},
              {"ci95_low", or_null(ci.low)},
              {"ci95_high", or_null(ci.high)},
              {"ci95_half", or_null(ci.half_width())}};
  if (s.n == 0) return out;
  double lo = INFINITY, hi = -INFINITY;
  for (double x : values)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  out["mean"] = s.mean;
  out["std"] = s.std;
  out["min"] = lo;
  out["max"] = hi;
  return out;
}

json point_statistics(const std::vector<Axis>& axes, std::size_t seeds_per_point,
                      const std::vector<json>& records) {
  json rows = json::array();
  if (seeds_per_point == 0) return rows;
  for (std::size_t start = 0; start < records.size(); start += seeds_per_point) {
    const std::size_t end = std::min(records.size(), start + seeds_per_point);
    json row;
    json values = json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) values[axes[a].key] = records[start]["values"][a];
    row["values"] = values;
    row["runs"] = end - start;
    std::size_t failed = 0;
    std::map<std::string, int> modes;
    for (std::size_t i = start; i < end; ++i) {
      if (records[i]["status"] != "complete") {
        ++failed;
        continue;
      }
      const json mode = record_value(records[i], "fracture_mode");
      if (mode.is_string()) ++modes[mode.get<std::string>()];
    }
    row["failed_runs"] = failed;
    row["fracture_modes"] = modes;
    json metrics = json::object();
    for (const auto& m : statistic_metrics()) {
      std::vector<double> v;
      for (std::size_t i = start; i < end; ++i) {
        if (records[i]["status"] != "complete") continue;
        const json x = record_value(records[i], m);
        // Booleans (specimen_failed) count as 0/1: their mean is the fraction of seeds.
        v.push_back(x.is_boolean() ? double(x.get<bool>()) : is_number(x) ? x.get<double>() : NAN);
      }
      metrics[m] = statistics(v);
    }
    row["metrics"] = metrics;
    rows.push_back(row);
  }
  return rows;
}

namespace {
/// Each metric's group of columns in sweep_stats.csv, in this order: the original five, then the
/// 95 % interval of the mean (docs/theory/statistics.md §4).
constexpr const char* kStatColumns[] = {"mean", "std",      "min",       "max",
                                        "n",    "ci95_low", "ci95_high", "ci95_half"};
}  // namespace

std::string stats_csv(const std::vector<Axis>& axes, const json& stats) {
  std::ostringstream os;
  for (const auto& a : axes) os << a.key << ",";
  os << "runs,failed_runs";
  for (const auto& m : statistic_metrics())
    for (const char* s : kStatColumns) os << "," << m << "_" << s;
  os << ",fracture_modes\n";
  for (const auto& row : stats) {
    for (const auto& a : axes) os << csv_cell(row["values"][a.key]) << ",";
    os << row["runs"].get<long>() << "," << row["failed_runs"].get<long>();
    for (const auto& m : statistic_metrics()) {
      const json& st = row["metrics"][m];
      for (const char* s : kStatColumns)
        os << "," << (st.contains(s) ? csv_cell(st[s]) : std::string());
    }
    std::string modes;
    for (const auto& [mode, n] : row["fracture_modes"].items())
      modes += (modes.empty() ? "" : " ") + mode + ":" + std::to_string(n.get<int>());
    os << "," << modes << "\n";
  }
  return os.str();
}

namespace {

json check(const std::string& name, const json& value, const std::string& criterion, bool passed,
           const std::string& paper) {
  return {{"check", name},
          {"value", value},
          {"criterion", criterion},
          {"passed", passed},
          {"paper", paper}};
}

/// Ratio checks over interface.strength_ratio: the lowest and highest ratio stand for the
/// paper's 0.5 and 2.5.
json strength_ratio_checks(const std::string& key, const json& stats) {
  json out = json::array();
  std::vector<std::pair<double, const json*>> rows;
  for (const auto& row : stats) {
    const std::string text = row["values"][key].get<std::string>();
    rows.emplace_back(std::stod(text), &row);
  }
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  if (rows.size() < 2) return out;
  const json& lo = *rows.front().second;
  const json& hi = *rows.back().second;
  char range[64];
  std::snprintf(range, sizeof range, "(%g)/(%g)", rows.back().first, rows.front().first);
  const auto ratio = [&](const std::string& m) { return mean_of(hi, m) / mean_of(lo, m); };
  const auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };

  const double rs = ratio("strength_normalized");
  out.push_back(check(std::string("strength") + range, num(rs), "between 1.5 and 3",
                      rs >= 1.5 && rs <= 3.0, "about 2"));
  const double re = ratio("fracture_energy_normalized_deg");
  out.push_back(
      check(std::string("fracture energy") + range, num(re), "at least 3", re >= 3.0, "about 10"));
  if (mean_of(hi, "specimen_failed") < 1.0)
    out.back()["note"] =
        "lower bound: at the highest ratio the specimen had not failed by the angle limit, and "
        "its energy is integrated up to that limit only";
  // A specimen that has not failed by the angle limit has no critical angle yet: its final angle
  // is a lower bound, and so is the ratio made with it.
  double ra = ratio("critical_angle_deg");
  const bool angle_bound = !std::isfinite(mean_of(hi, "critical_angle_deg")) &&
                           std::isfinite(mean_of(lo, "critical_angle_deg"));
  if (angle_bound) ra = mean_of(hi, "final_angle_deg") / mean_of(lo, "critical_angle_deg");
  out.push_back(
      check(std::string("critical angle") + range, num(ra), "at least 2", ra >= 2.0, "about 10"));
  if (angle_bound)
    out.back()["note"] =
        "lower bound: no critical angle by the angle limit at the highest ratio (its final angle "
        "is used)";

  // Where no critical angle was reached by the angle limit, the final angle stands in as its
  // lower bound (a rise stays a rise).
  const auto value = [](const json& row, const std::string& m) {
    const double v = mean_of(row, m);
    return m == "critical_angle_deg" && !std::isfinite(v) ? mean_of(row, "final_angle_deg") : v;
  };
  for (const char* m :
       {"strength_normalized", "critical_angle_deg", "fracture_energy_normalized_deg"}) {
    // "Rises with the ratio, allowing seed noise of 5 %": no point below 95 % of its predecessor.
    bool rises = true;
    double steepest = -INFINITY, from = NAN, to = NAN;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double a = value(*rows[i - 1].second, m), b = value(*rows[i].second, m);
      if (!(b >= 0.95 * a)) rises = false;
      // Steepness as d(mean)/d(ratio) between neighbouring ratios.
      const double slope = (b - a) / (rows[i].first - rows[i - 1].first);
      if (slope > steepest) steepest = slope, from = rows[i - 1].first, to = rows[i].first;
    }
    out.push_back(check(std::string(m) + " rises with the ratio", rises,
                        "each point at least 0.95 x the previous one", rises, "monotonic rise"));
    const bool near_one = from <= 1.0 + 1e-9 && to >= 1.0 - 1e-9;
    char where[64];
    std::snprintf(where, sizeof where, "%g-%g", from, to);
    out.push_back(check(std::string(m) + " steepest interval", where,
                        "the interval of largest d(mean)/d(ratio) reaches ratio 1", near_one,
                        "steepest change near 1"));
  }
  for (const auto& [r, row] : rows) {
    const double share = mean_of(*row, "interface_share");
    if (std::abs(r - 0.7) < 1e-9)
      out.push_back(check("interface share of broken bonds at 0.7", share, "at least 0.5",
                          share >= 0.5, "interfacial fracture"));
    if (std::abs(r - 2.5) < 1e-9)
      out.push_back(check("interface share of broken bonds at 2.5", share, "at most 0.25",
                          share <= 0.25, "matrix fracture"));
  }
  return out;
}

json kind_checks(const std::string& key, const json& stats) {
  json out = json::array();
  const json *narrow = nullptr, *wide = nullptr;
  for (const auto& row : stats) {
    if (row["values"][key] == "narrow") narrow = &row;
    if (row["values"][key] == "wide") wide = &row;
  }
  if (!narrow || !wide) return out;
  const auto ratio = [&](const std::string& m) { return mean_of(*wide, m) / mean_of(*narrow, m); };
  const auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const double e = ratio("fracture_energy_normalized_deg");
  out.push_back(check("fracture energy wide/narrow", num(e), "above 1", e > 1.0, "higher"));
  const double h = ratio("hardening_slope_per_deg");
  out.push_back(check("hardening slope wide/narrow", num(h), "above 1", h > 1.0, "1.3-1.4"));
  const double g = 1.0 / ratio("gradient_path_max_median_MPa_per_um");
  out.push_back(check("interface stress-intensity gradient narrow/wide (median of path maxima)",
                      num(g), "at least 1.5", g >= 1.5, "2-3"));
  const double s = ratio("strength_normalized"), a = ratio("critical_angle_deg");
  out.push_back(check("strength wide/narrow", num(s), "above 1", s > 1.0, "higher"));
  out.push_back(check("critical angle wide/narrow", num(a), "above 1", a > 1.0, "higher"));
  return out;
}

}  // namespace

json paper_checks(const std::vector<Axis>& axes, const json& stats) {
  if (axes.size() != 1) return json::array();
  if (axes[0].key == "interface.strength_ratio") return strength_ratio_checks(axes[0].key, stats);
  if (axes[0].key == "interface.kind") return kind_checks(axes[0].key, stats);
  return json::array();
}

}  // namespace cermet::study
