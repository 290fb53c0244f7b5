#include "study/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "study/claims.hpp"
#include "study/statistics.hpp"

namespace cermet::study {

namespace {

using nlohmann::json;

bool is_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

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
      // The kinetic guard and mass scaling (docs/theory/mass-scaling.md): the ratio's maximum
      // during the loading, the scaling mode, the time-step gain and the mass it added.
      {"kinetic_to_external_work_max_loading", "/results/kinetic_to_external_work/max_loading"},
      {"mass_scaling", "/performance/mass_scaling/mode"},
      {"time_step_gain", "/performance/mass_scaling/time_step_gain"},
      {"added_mass_fraction", "/performance/mass_scaling/added_mass_fraction"},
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
                                                   "kinetic_to_external_work_max_loading",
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

/// A sweep-level check made of a claim (claims.hpp): the claim's value, interval and verdict, the
/// fields the sweep's callers read (check, value, criterion, passed, paper), and its hints.
json check_of_claim(const std::string& name, const json& claim, const std::string& paper) {
  json c = {{"check", name},
            {"value", claim["value"]},
            {"interval", claim["interval"]},
            {"criterion", claim["criterion"]["text"]},
            {"verdict", claim["verdict"]},
            {"passed", claim["verdict"] == "reproduced"},
            {"claim", claim["id"]},
            {"paper", paper}};
  if (claim.contains("bound")) c["bound"] = claim["bound"];
  if (!claim["hint"].get<std::string>().empty()) c["note"] = claim["hint"];
  return c;
}

/// A trend of the means alone (no interval): passed or not, said so.
json means_check(const std::string& name, const json& value, const std::string& criterion,
                 bool passed, const std::string& paper) {
  return {{"check", name},          {"value", value},
          {"criterion", criterion}, {"verdict", passed ? "reproduced" : "not reproduced"},
          {"passed", passed},       {"basis", "means only, no interval"},
          {"paper", paper}};
}

const char* const kSweep = "sweep";

/// The ratio claims C1-C3 (claims.hpp) over interface.strength_ratio, the lowest and highest
/// ratio standing for the paper's 0.5 and 2.5; the rise and its steepest interval; C4 and C5.
json strength_ratio_checks(const std::string& key, const Parts& parts) {
  json out = json::array();
  const auto rows = parts.at(kSweep).distinct_numbers(key);
  if (rows.size() < 2) return out;
  // Named, not structured bindings: the lambda below captures them (clang refuses bindings).
  const double lo_ratio = rows.front().first, hi_ratio = rows.back().first;
  const auto& lo = rows.front().second;
  const auto& hi = rows.back().second;
  char range[64];
  std::snprintf(range, sizeof range, "(%g)/(%g)", hi_ratio, lo_ratio);
  const auto ratio_check = [&](const char* id, const std::string& name, const char* paper) {
    RatioClaim c = paper_ratio_claim(id);
    c.num_part = c.den_part = kSweep;
    c.num_point = {{key, hi}};
    c.den_point = {{key, lo}};
    out.push_back(check_of_claim(name + range, evaluate_ratio_claim(c, parts), paper));
  };
  ratio_check("C1", "strength", "about 2");
  ratio_check("C3", "fracture energy", "about 10");
  ratio_check("C2", "critical angle", "about 10");

  // The means, an unreached critical angle standing in by the final angle (its lower bound: a
  // rise stays a rise).
  const auto value = [&](const std::string& text, const std::string& m) {
    const Sample s = sample_at(parts, kSweep, {{key, text}}, m).sample;
    return s.n > 0 ? s.mean : NAN;
  };
  for (const char* m :
       {"strength_normalized", "critical_angle_deg", "fracture_energy_normalized_deg"}) {
    // "Rises with the ratio, allowing seed noise of 5 %": no point below 95 % of its predecessor.
    bool rises = true;
    double steepest = -INFINITY, from = NAN, to = NAN;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double a = value(rows[i - 1].second, m), b = value(rows[i].second, m);
      if (!(b >= 0.95 * a)) rises = false;
      // Steepness as d(mean)/d(ratio) between neighbouring ratios.
      const double slope = (b - a) / (rows[i].first - rows[i - 1].first);
      if (slope > steepest) steepest = slope, from = rows[i - 1].first, to = rows[i].first;
    }
    out.push_back(means_check(std::string(m) + " rises with the ratio", rises,
                              "each point at least 0.95 x the previous one", rises,
                              "monotonic rise"));
    const bool near_one = from <= 1.0 + 1e-9 && to >= 1.0 - 1e-9;
    char where[64];
    std::snprintf(where, sizeof where, "%g-%g", from, to);
    out.push_back(means_check(std::string(m) + " steepest interval", where,
                              "the interval of largest d(mean)/d(ratio) reaches ratio 1", near_one,
                              "steepest change near 1"));
  }
  if (lo_ratio <= 0.7 + 1e-9 && hi_ratio >= 1.6 - 1e-9) {
    const json c = evaluate_mode_change_claim(parts, kSweep, key);
    json check = check_of_claim("fracture mode from interfacial to matrix", c,
                                "change at or somewhat above ratio 1");
    check["criterion"] = c["criterion"]["text"];
    check["first_ratio_below_half"] = c["first_ratio_below_half"];
    out.push_back(check);
  }
  for (const auto& [r, text] : rows)
    if (std::abs(r - 2.5) < 1e-9)
      out.push_back(check_of_claim("interface share of broken bonds at 2.5",
                                   evaluate_intact_interface_claim(parts, kSweep, key, text),
                                   "interfaces virtually intact"));
  return out;
}

/// interface.kind narrow vs wide: C7's rule for energy, strength and critical angle, C8 for the
/// hardening slope and C6 for the interface gradient.
json kind_checks(const std::string& key, const Parts& parts) {
  json out = json::array();
  bool narrow = false, wide = false;
  for (std::size_t r = 0; r < parts.at(kSweep).rows(); ++r) {
    narrow |= parts.at(kSweep).cell(r, key) == "narrow";
    wide |= parts.at(kSweep).cell(r, key) == "wide";
  }
  if (!narrow || !wide) return out;
  const auto put = [&](RatioClaim c, const std::string& name, const char* paper) {
    const bool narrow_over_wide = c.id == "C6";
    c.num_part = c.den_part = kSweep;
    c.num_point = {{key, narrow_over_wide ? "narrow" : "wide"}};
    c.den_point = {{key, narrow_over_wide ? "wide" : "narrow"}};
    out.push_back(check_of_claim(name, evaluate_ratio_claim(c, parts), paper));
  };
  put(wide_over_narrow_claim("fracture_energy_normalized_deg"), "fracture energy wide/narrow",
      "higher");
  put(paper_ratio_claim("C8"), "hardening slope wide/narrow", "1.3-1.4");
  put(paper_ratio_claim("C6"),
      "interface stress-intensity gradient narrow/wide (median of path maxima)", "2-3");
  put(wide_over_narrow_claim("strength_normalized"), "strength wide/narrow", "higher");
  put(wide_over_narrow_claim("critical_angle_deg"), "critical angle wide/narrow", "higher");
  return out;
}

}  // namespace

json paper_checks(const std::vector<Axis>& axes, const std::vector<json>& records) {
  if (axes.size() != 1) return json::array();
  const Parts parts = {{kSweep, RunTable::of_records(axes, records)}};
  if (axes[0].key == "interface.strength_ratio") return strength_ratio_checks(axes[0].key, parts);
  if (axes[0].key == "interface.kind") return kind_checks(axes[0].key, parts);
  return json::array();
}

}  // namespace cermet::study
