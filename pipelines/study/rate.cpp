#include "study/rate.hpp"

#include "study/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "study/table.hpp"

namespace cermet::study {

using nlohmann::json;

namespace {

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

std::size_t group_count(const std::vector<Axis>& axes) {
  std::size_t g = 1;
  for (std::size_t a = 1; a < axes.size(); ++a) g *= axes[a].values.size();
  return g;
}

/// The values of the non-speed axes of group g (plan order: the first of them outermost).
json group_values(const std::vector<Axis>& axes, std::size_t g) {
  json v = json::object();
  std::size_t stride = group_count(axes);
  for (std::size_t a = 1; a < axes.size(); ++a) {
    stride /= axes[a].values.size();
    v[axes[a].key] = axes[a].values[(g / stride) % axes[a].values.size()];
  }
  return v;
}

double number_or_nan(const json& v) { return finite_number(v) ? v.get<double>() : NAN; }

}  // namespace

const std::vector<std::string>& rate_metrics() {
  static const std::vector<std::string> m = {"strength_normalized", "critical_angle_deg",
                                             "fracture_energy_normalized_deg"};
  return m;
}

const std::vector<RateDiagnostic>& rate_diagnostics() {
  static const std::vector<RateDiagnostic> d = {
      {"kinetic_to_external_work_at_peak", "/results/kinetic_to_external_work_at_peak"},
      {"load_linearity_r2", "/results/load_linearity/r2"},
      {"load_linearity_max_deviation", "/results/load_linearity/max_deviation_fraction"},
      {"final_angle_deg", "/results/final_angle_deg"},
      {"steps", "/steps"},
  };
  return d;
}

json diagnostic_value(const json& record, const std::string& name) {
  for (const auto& d : rate_diagnostics()) {
    if (d.name != name) continue;
    const json& s = record.at("summary");
    const json::json_pointer p(d.pointer);
    return s.contains(p) ? s.at(p) : json(nullptr);
  }
  return nullptr;
}

json seed_spread(const std::vector<double>& values) {
  const Sample s = sample_of(values);
  if (s.n < 2) return {{"n", s.n}, {"std", nullptr}, {"ci95_half_width", nullptr}};
  return {{"n", s.n},
          {"mean", s.mean},
          {"std", s.std},
          {"ci95_half_width", mean_interval(s).half_width()}};
}

json evaluate_rate(const std::vector<Axis>& axes, const std::vector<json>& records,
                   const std::vector<json>& spread_records, std::size_t extra_seeds,
                   double tolerance) {
  const std::size_t groups = group_count(axes);
  const std::size_t speeds = axes.empty() ? 0 : axes[0].values.size();
  json rows = json::array();
  std::vector<bool> acceptable(speeds, true);
  json largest = json::array();
  for (std::size_t v = 0; v < speeds; ++v) {
    json l = json::object();
    for (const auto& m : rate_metrics()) l[m] = 0.0;
    largest.push_back(l);
  }
  json spreads = json::array();
  for (std::size_t g = 0; g < groups && records.size() >= speeds * groups; ++g) {
    const json& reference = records[g];  // the slowest speed (the plan sorts speeds ascending)
    const json& fastest = records[(speeds - 1) * groups + g];
    json spread = json::object();
    for (const auto& m : rate_metrics()) {
      std::vector<double> v = {number_or_nan(record_value(fastest, m))};
      for (std::size_t s = 0; s < extra_seeds && g * extra_seeds + s < spread_records.size(); ++s)
        v.push_back(number_or_nan(record_value(spread_records[g * extra_seeds + s], m)));
      spread[m] = seed_spread(v);
    }
    spreads.push_back({{"group", group_values(axes, g)}, {"spread", spread}});
    for (std::size_t v = 0; v < speeds; ++v) {
      const json& r = records[v * groups + g];
      json row = {{"speed_m_per_s", std::stod(axes[0].values[v])},
                  {"group", group_values(axes, g)},
                  {"status", r.at("status")},
                  {"run_dir", r.at("run_dir")}};
      json metrics = json::object();
      for (const auto& m : rate_metrics()) {
        const json x = record_value(r, m), x0 = record_value(reference, m);
        json cell = {{"value", x}, {"reference", x0}};
        const json& sp = spread[m];
        bool resolved = false;
        std::string basis;
        if (!finite_number(x) && !finite_number(x0)) {
          cell["change"] = 0.0;
          basis = "absent at both speeds";
        } else if (!finite_number(x) || !finite_number(x0)) {
          resolved = true;  // the event (e.g. a critical angle) appears or disappears
          basis = "present at one speed only";
        } else {
          const double d = x.get<double>() - x0.get<double>();
          const double rel = x0.get<double>() != 0 ? d / std::abs(x0.get<double>()) : NAN;
          cell["change"] = d;
          cell["relative_change"] = std::isfinite(rel) ? json(rel) : json(nullptr);
          if (finite_number(sp["std"])) {
            resolved = std::abs(d) > sp["std"].get<double>();
            basis = "|change| vs seed std";
          } else {
            resolved = !(std::abs(rel) <= tolerance);
            basis = "|relative change| vs tolerance (no seed spread)";
          }
          if (std::isfinite(rel))
            largest[v][m] = std::max(largest[v][m].get<double>(), std::abs(rel));
        }
        cell["seed_std"] = sp["std"];
        cell["resolved"] = resolved;
        cell["basis"] = basis;
        if (v > 0 && resolved) acceptable[v] = false;
        metrics[m] = cell;
      }
      row["metrics"] = metrics;
      json diag = json::object();
      for (const auto& d : rate_diagnostics()) diag[d.name] = diagnostic_value(r, d.name);
      row["diagnostics"] = diag;
      rows.push_back(row);
    }
  }
  // The fastest speed below which every speed is acceptable: a faster speed that happens to land
  // inside the spread again does not count.
  json chosen = nullptr;
  for (std::size_t v = 0; v < speeds && acceptable[v]; ++v) chosen = std::stod(axes[0].values[v]);
  json per_speed = json::array();
  for (std::size_t v = 0; v < speeds; ++v)
    per_speed.push_back({{"speed_m_per_s", std::stod(axes[0].values[v])},
                         {"acceptable", bool(acceptable[v])},
                         {"largest_relative_change", largest[v]}});
  json ev = {{"reference_speed_m_per_s", speeds ? json(std::stod(axes[0].values[0])) : json()},
             {"criterion",
              "a speed is acceptable when no metric of any group changes from the slowest speed by "
              "more than the seed standard deviation measured at the fastest speed (or, without "
              "seed spread, by more than the relative tolerance); a null metric at one speed only "
              "counts as a change"},
             {"tolerance", tolerance},
             {"seed_spread", spreads},
             {"speeds", per_speed},
             {"rows", rows},
             {"chosen_speed_m_per_s", chosen}};
  ev["verdict"] = rate_verdict(ev);
  return ev;
}

std::string rate_csv(const std::vector<Axis>& axes, const json& ev) {
  std::ostringstream os;
  os << "speed_m_per_s";
  for (std::size_t a = 1; a < axes.size(); ++a) os << "," << axes[a].key;
  os << ",status";
  for (const auto& m : rate_metrics())
    os << "," << m << "," << m << "_change," << m << "_relative_change," << m << "_seed_std," << m
       << "_resolved";
  for (const auto& d : rate_diagnostics()) os << "," << d.name;
  os << ",run_dir\n";
  for (const auto& row : ev.at("rows")) {
    os << csv_cell(row["speed_m_per_s"]);
    for (std::size_t a = 1; a < axes.size(); ++a) os << "," << csv_cell(row["group"][axes[a].key]);
    os << "," << csv_cell(row["status"]);
    for (const auto& m : rate_metrics()) {
      const json& c = row["metrics"][m];
      os << "," << csv_cell(c["value"]) << "," << csv_cell(c.value("change", json())) << ","
         << csv_cell(c.value("relative_change", json())) << "," << csv_cell(c["seed_std"]) << ","
         << csv_cell(c["resolved"]);
    }
    for (const auto& d : rate_diagnostics()) os << "," << csv_cell(row["diagnostics"][d.name]);
    os << "," << csv_cell(row["run_dir"]) << "\n";
  }
  return os.str();
}

std::string rate_verdict(const json& ev) {
  char buf[320];
  const json& chosen = ev.at("chosen_speed_m_per_s");
  const json& ref = ev.at("reference_speed_m_per_s");
  if (chosen.is_null() || !ref.is_number()) return "no speed evaluated";
  if (chosen.get<double>() == ref.get<double>()) {
    std::snprintf(buf, sizeof buf,
                  "only the slowest speed (%g m/s) is acceptable: every faster speed moves a "
                  "metric by more than the seed spread",
                  ref.get<double>());
  } else {
    std::snprintf(buf, sizeof buf,
                  "%g m/s is the fastest speed whose strength, critical angle and fracture energy "
                  "stay within the seed spread of the %g m/s run",
                  chosen.get<double>(), ref.get<double>());
  }
  return buf;
}

}  // namespace cermet::study
