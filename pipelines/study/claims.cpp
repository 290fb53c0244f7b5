#include "study/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "study/table.hpp"

namespace cermet::study {

namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

std::string interval_text(const Interval& i) {
  return i.defined ? "[" + fmt(i.low) + ", " + fmt(i.high) + "]" : "(no interval)";
}

bool parse_number(const std::string& s, double& x) {
  if (s.empty()) return false;
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// Two cells name the same varied value: equal numbers (to rounding) or equal text.
bool same_value(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  if (parse_number(a, x) && parse_number(b, y))
    return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x));
  return a == b;
}

std::string short_key(const std::string& key) { return key.substr(key.rfind('.') + 1); }

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json interval_json(const Interval& i) {
  return i.defined ? json::array({i.low, i.high}) : json(nullptr);
}

std::string criterion_text(double low, double high) {
  if (std::isinf(high) && std::isinf(low)) return "any";
  if (std::isinf(high)) return "above " + fmt(low);
  if (std::isinf(low)) return "below " + fmt(high);
  return "[" + fmt(low) + ", " + fmt(high) + "]";
}

json criterion_json(double low, double high) {
  return {{"low", number_or_null(low)},
          {"high", number_or_null(high)},
          {"text", criterion_text(low, high)}};
}

std::string joined(const std::vector<std::string>& parts, const std::string& sep = "; ") {
  std::string s;
  for (const auto& p : parts)
    if (!p.empty()) s += (s.empty() ? "" : sep) + p;
  return s;
}

/// The pieces of a hint joined by joined().
std::vector<std::string> split_hints(const std::string& hint) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < hint.size()) {
    const std::size_t end = std::min(hint.find("; ", start), hint.size());
    out.push_back(hint.substr(start, end - start));
    start = end + 2;
  }
  return out;
}

/// Why an interval gave the verdict it gave against [low, high] (statistics.md §3).
void interval_hints(Judgement& j, double low, double high) {
  if (!j.interval.defined) return;
  const Interval& i = j.interval;
  if (j.verdict == Verdict::not_reproduced) {
    if (i.high < low) j.hints.push_back("interval " + interval_text(i) + " lies below " + fmt(low));
    if (i.low > high)
      j.hints.push_back("interval " + interval_text(i) + " lies above " + fmt(high));
    return;
  }
  if (j.verdict != Verdict::not_resolved) return;
  for (double bound : {low, high})
    if (std::isfinite(bound) && i.low < bound && bound < i.high)
      j.hints.push_back("interval " + interval_text(i) + " straddles the bound " + fmt(bound));
}

/// The hints of samples that cannot be judged at all; true when the judgement stops here.
bool missing_hints(Judgement& j, const std::vector<const PointSample*>& samples) {
  bool missing = false;
  std::vector<std::string> said;
  for (const PointSample* s : samples) {
    std::string h;
    if (s->part_missing)
      h = "part " + s->part + " missing";
    else if (s->sample.n == 0)
      h = s->complete_runs == 0 ? "no complete run at " + s->label()
                                : "no value of " + s->metric + " at " + s->label();
    if (h.empty() || std::find(said.begin(), said.end(), h) != said.end()) continue;
    said.push_back(h);
    j.hints.push_back(h);
    missing = true;
  }
  return missing;
}

void sample_hints(Judgement& j, const std::vector<const PointSample*>& samples) {
  for (const PointSample* s : samples) {
    if (s->sample.n == 1) j.hints.push_back("n = 1 at " + s->label() + ": no interval");
    if (s->failed_runs > 0)
      j.hints.push_back(std::to_string(s->failed_runs) + " failed run(s) at " + s->label() +
                        " left out");
  }
}

std::string bound_hint(const PointSample& s) {
  const std::string what = s.metric == "critical_angle_deg"
                               ? "no critical angle by the angle limit: the final angle stands in"
                               : "energy integrated only up to the angle limit";
  return std::to_string(s.lower_bounds) + " of " + std::to_string(s.sample.n) + " specimen(s) at " +
         s.label() + " had not failed (" + what + ")";
}

json point_json(const PointSample& s) {
  json p = json::object();
  for (const auto& [k, v] : s.point) p[k] = v;
  json j = {{"part", s.part},
            {"point", p},
            {"metric", s.metric},
            {"n", s.sample.n},
            {"mean", s.sample.n > 0 ? number_or_null(s.sample.mean) : json(nullptr)},
            {"std", s.sample.n > 1 ? number_or_null(s.sample.std) : json(nullptr)},
            {"ci95", interval_json(mean_interval(s.sample))},
            {"complete_runs", s.complete_runs},
            {"failed_runs", s.failed_runs},
            {"lower_bounds", s.lower_bounds}};
  if (s.part_missing) j["part_missing"] = true;
  if (s.cracked_gradient_runs > 0) j["cracked_gradient_runs"] = s.cracked_gradient_runs;
  return j;
}

/// "2.1 [1.8, 2.4]" with "≥" for a lower bound and "≤" for an upper one.
std::string ours_text(const Judgement& j) {
  if (!std::isfinite(j.value)) return "-";
  const std::string prefix = j.bound == "lower" ? ">= " : j.bound == "upper" ? "<= " : "";
  return prefix + fmt(j.value) + " " + interval_text(j.interval);
}

void put_judgement(json& c, const Judgement& j, double low, double high) {
  c["value"] = number_or_null(j.value);
  c["interval"] = interval_json(j.interval);
  c["criterion"] = criterion_json(low, high);
  c["verdict"] = verdict_name(j.verdict);
  if (!j.bound.empty()) c["bound"] = j.bound;
  c["hint"] = joined(j.hints);
  c["ours"] = ours_text(j);
  if (j.verdict != Verdict::reproduced) c["reason"] = "";
}

json claim_head(const std::string& id, const std::string& title, const std::string& paper,
                const std::string& quantity) {
  return {{"id", id}, {"title", title}, {"paper", paper}, {"quantity", quantity}};
}

std::string point_text(const std::string& part, const Point& p) {
  std::string s = part;
  for (const auto& [k, v] : p) s += " " + short_key(k) + "=" + v;
  return s;
}

/// The distinct values of `keys` in the table, in row order.
std::vector<Point> distinct_points(const RunTable& t, const std::vector<std::string>& keys) {
  std::vector<Point> points;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Point p;
    for (const auto& k : keys) p.emplace_back(k, t.cell(r, k));
    const bool seen = std::any_of(points.begin(), points.end(), [&](const Point& q) {
      for (std::size_t i = 0; i < keys.size(); ++i)
        if (!same_value(q[i].second, p[i].second)) return false;
      return true;
    });
    if (!seen) points.push_back(p);
  }
  return points;
}

const char* const kStrength = "strength_normalized";
const char* const kAngle = "critical_angle_deg";
const char* const kEnergy = "fracture_energy_normalized_deg";
const char* const kShare = "interface_share";
const char* const kRatioKey = "interface.strength_ratio";

const std::vector<std::pair<const char*, const char*>>& three_metrics() {
  static const std::vector<std::pair<const char*, const char*>> m = {
      {kStrength, "strength"}, {kAngle, "critical angle"}, {kEnergy, "fracture energy"}};
  return m;
}

std::string ratio_quantity(const RatioClaim& c) {
  std::string q = "mean " + c.metric + " at " + point_text(c.num_part, c.num_point) + " / at " +
                  point_text(c.den_part, c.den_point) + (c.same_seeds ? " (same seeds)" : "") +
                  "; log-delta 95 % interval";
  if (c.metric == kAngle)
    q += "; a specimen without a critical angle gives its final angle as a lower bound";
  if (c.metric == kEnergy) q += "; an unfailed specimen's energy is a lower bound";
  return q;
}

/// A sub-result (one ratio of C7, the modified layer, the informational tables) as JSON.
json sub_result(const RatioClaim& spec, const Parts& parts, bool judged = true) {
  json c = evaluate_ratio_claim(spec, parts);
  json s = {{"metric", spec.metric},       {"points", c["points"]},  {"value", c["value"]},
            {"interval", c["interval"]},   {"ours", c["ours"]},      {"hint", c["hint"]},
            {"criterion", c["criterion"]}, {"verdict", c["verdict"]}};
  if (c.contains("bound")) s["bound"] = c["bound"];
  if (!judged) s.erase("criterion"), s.erase("verdict");
  return s;
}

Verdict verdict_of(const json& j) {
  const std::string v = j.value("verdict", "");
  return v == "reproduced"       ? Verdict::reproduced
         : v == "not reproduced" ? Verdict::not_reproduced
                                 : Verdict::not_resolved;
}

/// All sub-results reproduced: reproduced; any not reproduced: not reproduced; else not resolved.
Verdict all_of(const std::vector<Verdict>& vs) {
  if (std::any_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::not_reproduced; }))
    return Verdict::not_reproduced;
  if (!vs.empty() &&
      std::all_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::reproduced; }))
    return Verdict::reproduced;
  return Verdict::not_resolved;
}

const char* const kNarrowPart = "fig6";
const char* const kWideLinearPart = "wide_linear";
const char* const kWidePowerPart = "wide_power";

/// Wide over narrow of `metric` at `ratio`: the linear zone of `width` (wide_linear) or, with
/// an empty width, the power profile (wide_power); narrow = fig6 at the same ratio.
RatioClaim wide_spec(const std::string& metric, const std::string& ratio,
                     const std::string& width) {
  RatioClaim s = wide_over_narrow_claim(metric);
  s.num_part = width.empty() ? kWidePowerPart : kWideLinearPart;
  s.num_point = width.empty() ? Point{{kRatioKey, ratio}}
                              : Point{{"interface.width_um", width}, {kRatioKey, ratio}};
  s.den_part = kNarrowPart;
  s.den_point = {{kRatioKey, ratio}};
  return s;
}

json c7_claim(const Parts& parts) {
  json c = claim_head(
      "C7", "wide zones raise strength, deformation and energy",
      "\"This leads to a sharp increase in the strength and deformation characteristics of the "
      "composite, as well as the fracture energy\"",
      "at interface.strength_ratio 0.7: mean of each metric over the wide linear 0.8 um zone "
      "(wide_linear) / over the narrow interface (fig6), log-delta 95 % interval; unfailed "
      "specimens give lower bounds");
  std::vector<Verdict> vs;
  std::vector<std::string> ours;
  std::vector<std::vector<std::string>> pieces;  // each metric's hints
  c["sub_results"] = json::array();
  for (const auto& [metric, name] : three_metrics()) {
    json s = sub_result(wide_spec(metric, "0.7", "0.8"), parts);
    s["name"] = name;
    vs.push_back(verdict_of(s));
    pieces.push_back(split_hints(s["hint"].get<std::string>()));
    ours.push_back(std::string(name) + " " + s["ours"].get<std::string>());
    c["sub_results"].push_back(s);
  }
  // A hint all three metrics share (a missing part) is said once; the others name their metric.
  std::vector<std::string> hints;
  const auto add = [&](const std::string& h) {
    if (std::find(hints.begin(), hints.end(), h) == hints.end()) hints.push_back(h);
  };
  for (std::size_t m = 0; m < pieces.size(); ++m)
    for (const auto& h : pieces[m]) {
      const bool shared = std::all_of(pieces.begin(), pieces.end(), [&](const auto& p) {
        return std::find(p.begin(), p.end(), h) != p.end();
      });
      add(shared ? h : std::string(three_metrics()[m].second) + ": " + h);
    }
  const std::vector<std::string>& unique = hints;
  const Verdict v = all_of(vs);
  c["value"] = nullptr;
  c["interval"] = nullptr;
  c["criterion"] = criterion_json(1.0, kInf);
  c["criterion"]["text"] = "each of the three ratios above 1";
  c["verdict"] = verdict_name(v);
  c["hint"] = joined(unique);
  c["ours"] = joined(ours);
  if (v != Verdict::reproduced) c["reason"] = "";
  return c;
}

json wide_zone_table(const Parts& parts) {
  json rows = json::array();
  for (const char* ratio : {"0.7", "1.0"})
    for (const char* width : {"0.4", "0.8", "1.2", ""}) {
      json row = {{"zone", *width ? std::string("linear ") + width + " um" : "power p = 2, 0.8 um"},
                  {"strength_ratio", ratio}};
      for (const auto& [metric, name] : three_metrics())
        row[metric] = sub_result(wide_spec(metric, ratio, width), parts);
      rows.push_back(row);
    }
  return rows;
}

const char* const kModifiedPart = "modified";

json modified_claim(const Parts& parts) {
  json c = claim_head(
      "M", "modified surface layer against the original structure",
      "(none: the paper builds the modified-layer model, Fig. 3, and states no result for it)",
      "per point of part modified: mean of each metric / mean over fig6 at interface."
      "strength_ratio 1.0 with the same seeds; log-delta 95 % interval");
  c["sub_results"] = json::array();
  std::vector<std::string> hints;
  const auto it = parts.find(kModifiedPart);
  if (it == parts.end()) {
    hints.push_back(std::string("part ") + kModifiedPart + " missing");
  } else {
    for (const Point& p :
         distinct_points(it->second, {"modified_layer.dissolved_fraction", "nano.content"})) {
      json row = {{"point", json::object()}};
      for (const auto& [k, v] : p) row["point"][k] = v;
      for (const auto& [metric, name] : three_metrics()) {
        RatioClaim s;
        s.id = "M";
        s.metric = metric;
        s.num_part = kModifiedPart;
        s.num_point = p;
        s.den_part = kNarrowPart;
        s.den_point = {{kRatioKey, "1.0"}};
        s.same_seeds = true;
        row[metric] = sub_result(s, parts, false);
      }
      c["sub_results"].push_back(row);
    }
    if (c["sub_results"].empty()) hints.push_back("part modified has no rows");
  }
  if (parts.find(kNarrowPart) == parts.end())
    hints.push_back(std::string("part ") + kNarrowPart + " missing (the original)");
  c["value"] = nullptr;
  c["interval"] = nullptr;
  c["criterion"] = {{"low", nullptr}, {"high", nullptr}, {"text", "none"}};
  c["verdict"] = "no claim in the paper";
  c["hint"] = joined(hints);
  c["ours"] = "see the modified-layer table";
  return c;
}

const char* const kResolutionPart = "resolution";
const char* const kSizeKey = "mca.automaton_size_um";

/// The automaton sizes of a resolution part, coarsest first (changes are measured from it), and
/// the table's head; no sizes and a "missing" hint in `table` when the part is absent.
std::vector<std::pair<double, std::string>> sizes_coarsest_first(const Parts& parts,
                                                                 const char* part, json& table) {
  table = {{"part", part}, {"rows", json::array()}};
  const auto it = parts.find(part);
  if (it == parts.end()) {
    table["hint"] = std::string("part ") + part + " missing";
    return {};
  }
  auto sizes = it->second.distinct_numbers(kSizeKey);
  std::reverse(sizes.begin(), sizes.end());
  return sizes;
}

json resolution_table(const Parts& parts) {
  json out;
  const auto sizes = sizes_coarsest_first(parts, kResolutionPart, out);
  for (const auto& [size, text] : sizes) {
    json row = {{"automaton_size_um", size}};
    for (const auto& [metric, name] : three_metrics()) {
      const PointSample s = sample_at(parts, kResolutionPart, {{kSizeKey, text}}, metric);
      const PointSample coarse =
          sample_at(parts, kResolutionPart, {{kSizeKey, sizes.front().second}}, metric);
      const Judgement j = judge_ratio(s, coarse, -kInf, kInf);
      json m = point_json(s);
      m["change_from_coarsest"] = number_or_null(j.value - 1.0);
      m["change_interval"] = j.interval.defined
                                 ? json::array({j.interval.low - 1.0, j.interval.high - 1.0})
                                 : json(nullptr);
      if (!j.bound.empty()) m["bound"] = j.bound;
      m["hint"] = joined(j.hints);
      row[metric] = m;
    }
    out["rows"].push_back(row);
  }
  return out;
}

const char* const kFig8ResolutionPart = "fig8_resolution";

/// C6 and C8 judged again at every automaton size of part fig8_resolution (the pre-fracture state
/// of Fig. 8 at several d): is the gradient ratio a property of the zones or of the resolution?
/// Same quantities and ranges as C6 and C8; informational (the claims themselves use part fig8).
json fig8_resolution_table(const Parts& parts) {
  json out;
  const auto sizes = sizes_coarsest_first(parts, kFig8ResolutionPart, out);
  for (const auto& [size, text] : sizes) {
    json row = {{"automaton_size_um", size}};
    for (const char* id : {"C6", "C8"}) {
      RatioClaim spec = paper_ratio_claim(id);
      spec.num_part = spec.den_part = kFig8ResolutionPart;
      spec.num_point.emplace_back(kSizeKey, text);
      spec.den_point.emplace_back(kSizeKey, text);
      row[id] = sub_result(spec, parts);
    }
    out["rows"].push_back(row);
  }
  return out;
}

std::string md_cell(std::string s) {
  std::string o;
  for (char ch : s)
    o += ch == '|' ? std::string("\\|") : ch == '\n' ? std::string(" ") : std::string(1, ch);
  return o;
}

std::string mean_ci_text(const json& p) {
  if (p["mean"].is_null()) return "-";
  std::string s = fmt(p["mean"].get<double>());
  if (!p["ci95"].is_null())
    s += " [" + fmt(p["ci95"][0].get<double>()) + ", " + fmt(p["ci95"][1].get<double>()) + "]";
  s += " (n = " + std::to_string(p["n"].get<long>()) + ")";
  if (p["lower_bounds"].get<long>() > 0) s = ">= " + s;
  return s;
}

}  // namespace

// ---- the run table -------------------------------------------------------------------------

RunTable RunTable::parse(const std::string& text, const std::string& origin) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row(1);
  bool quoted = false, any = false;
  const auto end_row = [&] {
    if (any) rows.push_back(row);
    row.assign(1, std::string());
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
        row.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        row.back() += c;
    } else if (c == '"') {
      quoted = any = true;
    } else if (c == ',') {
      row.emplace_back(), any = true;
    } else if (c == '\n') {
      end_row();
    } else if (c != '\r') {
      row.back() += c, any = true;
    }
  }
  end_row();
  RunTable t;
  t.origin_ = origin;
  if (rows.empty()) return t;
  for (std::size_t c = 0; c < rows[0].size(); ++c) t.index_[rows[0][c]] = c;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != rows[0].size())
      throw io::InputError(io::input_message(origin, "row " + std::to_string(r + 1),
                                             std::to_string(rows[r].size()) +
                                                 " cells under a header of " +
                                                 std::to_string(rows[0].size()),
                                             "one cell per column"));
    t.cells_.push_back(std::move(rows[r]));
  }
  return t;
}

RunTable RunTable::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError(io::input_message(file.string(), "", "cannot be read"));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string());
}

RunTable RunTable::of_records(const std::vector<Axis>& axes, const std::vector<json>& records) {
  return parse(sweep_csv(axes, records), "the sweep's records");
}

const std::string& RunTable::cell(std::size_t row, const std::string& column) const {
  static const std::string empty;
  const auto it = index_.find(column);
  return it == index_.end() ? empty : cells_.at(row).at(it->second);
}

double RunTable::number(std::size_t row, const std::string& column) const {
  const std::string& s = cell(row, column);
  if (s == "true") return 1.0;
  if (s == "false") return 0.0;
  double x = 0;
  return parse_number(s, x) ? x : std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& claim_part_names() {
  static const std::vector<std::string> names = {
      "fig6", "wide_linear", "wide_power", "modified", "fig8", "fig8_resolution", "resolution"};
  return names;
}

std::vector<std::pair<double, std::string>> RunTable::distinct_numbers(
    const std::string& column) const {
  std::vector<std::pair<double, std::string>> out;
  for (const auto& p : distinct_points(*this, {column})) {
    double x = 0;
    if (parse_number(p[0].second, x)) out.emplace_back(x, p[0].second);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string PointSample::label() const { return point_text(part, point); }

// ---- samples and judgements -----------------------------------------------------------------

PointSample sample_at(const Parts& parts, const std::string& part, const Point& point,
                      const std::string& metric, const std::vector<long>* seeds) {
  PointSample ps;
  ps.part = part;
  ps.point = point;
  ps.metric = metric;
  const auto it = parts.find(part);
  if (it == parts.end()) {
    ps.part_missing = true;
    return ps;
  }
  const RunTable& t = it->second;
  const bool has_status = t.has("status");
  const bool gradient = metric.rfind("gradient_", 0) == 0 && t.has("gradient_broken_bonds");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const bool match = std::all_of(point.begin(), point.end(), [&](const auto& kv) {
      return t.has(kv.first) && same_value(t.cell(r, kv.first), kv.second);
    });
    if (!match) continue;
    const long seed = std::lround(t.number(r, "seed"));
    if (seeds && std::find(seeds->begin(), seeds->end(), seed) == seeds->end()) continue;
    if (has_status && t.cell(r, "status") != "complete") {
      ++ps.failed_runs;
      continue;
    }
    ++ps.complete_runs;
    ps.seeds.push_back(seed);
    double x = t.number(r, metric);
    bool bound = false;
    // paper-claims.md §2: an unfailed specimen bounds its critical angle and energy from below.
    if (metric == kAngle && !std::isfinite(x)) {
      x = t.number(r, "final_angle_deg");
      bound = std::isfinite(x);
    } else if (metric == kEnergy && std::isfinite(x) && t.cell(r, "specimen_failed") == "false") {
      bound = true;
    }
    if (bound) ++ps.lower_bounds;
    if (gradient && t.number(r, "gradient_broken_bonds") > 0) ++ps.cracked_gradient_runs;
    ps.values.push_back(x);
  }
  ps.sample = sample_of(ps.values);
  return ps;
}

Judgement judge_ratio(const PointSample& a, const PointSample& b, double low, double high) {
  Judgement j;
  if (missing_hints(j, {&a, &b})) return j;
  if (b.sample.mean != 0.0) j.value = a.sample.mean / b.sample.mean;
  j.interval = ratio_interval(a.sample, b.sample);
  sample_hints(j, {&a, &b});
  if (!j.interval.defined && a.sample.n > 1 && b.sample.n > 1)
    j.hints.push_back("a mean is zero or the two means differ in sign: no ratio interval");
  const Verdict base = verdict_in_range(j.interval, low, high);
  if (a.lower_bounds > 0 && b.lower_bounds > 0) {
    j.bound = "both";
    j.hints.push_back(bound_hint(a));
    j.hints.push_back(bound_hint(b));
    j.hints.push_back("bounds at both points: the ratio bounds nothing");
    j.verdict = Verdict::not_resolved;
    return j;
  }
  if (a.lower_bounds > 0 || b.lower_bounds > 0) {
    // A lower bound of the numerator bounds the ratio from below, of the denominator from above.
    const bool lower = a.lower_bounds > 0;
    j.bound = lower ? "lower" : "upper";
    j.hints.push_back(bound_hint(lower ? a : b));
    const Interval& i = j.interval;
    if (i.defined && (lower ? i.low > high : i.high < low)) {
      j.verdict = Verdict::not_reproduced;
      j.hints.push_back(std::string("the ") + j.bound + " bound already lies " +
                        (lower ? "above " + fmt(high) : "below " + fmt(low)));
    } else if (base == Verdict::reproduced) {
      // A bound inside the range shows one side of the claim only: reproduced when the range is
      // open on the other side, otherwise not resolved (docs/theory/paper-claims.md §2).
      const double untested = lower ? high : low;
      j.verdict = std::isfinite(untested) ? Verdict::not_resolved : Verdict::reproduced;
      if (std::isfinite(untested))
        j.hints.push_back("the bound lies inside: the true ratio is " +
                          std::string(lower ? "at least" : "at most") + " this, but " +
                          (lower ? "staying below " : "staying above ") + fmt(untested) +
                          " is not shown");
    } else {
      j.verdict = Verdict::not_resolved;
      if (i.defined && (lower ? i.high < low : i.low > high))
        j.hints.push_back(std::string("a ") + j.bound + " bound " +
                          (lower ? "below " + fmt(low) : "above " + fmt(high)) +
                          " says nothing: the true ratio may lie inside");
      else
        interval_hints(j, low, high);
    }
    return j;
  }
  j.verdict = base;
  interval_hints(j, low, high);
  return j;
}

Judgement judge_share(const PointSample& s, double low, double high) {
  Judgement j;
  if (missing_hints(j, {&s})) return j;
  j.value = s.sample.mean;
  j.interval = clipped(mean_interval(s.sample), 0.0, 1.0);  // a share's mean lies in [0, 1]
  sample_hints(j, {&s});
  j.verdict = verdict_in_range(j.interval, low, high);
  interval_hints(j, low, high);
  return j;
}

// ---- the claims -----------------------------------------------------------------------------

RatioClaim paper_ratio_claim(const std::string& id) {
  const Point lo = {{kRatioKey, "0.5"}}, hi = {{kRatioKey, "2.5"}};
  const Point narrow = {{"interface.kind", "narrow"}}, wide = {{"interface.kind", "wide"}};
  if (id == "C1")
    return {"C1",
            "strength about x2 from the weakest to the strongest interface",
            "\"increasing the strength of the interphase boundaries leads to a twofold increase in "
            "the strength of the composite\"",
            kStrength,
            "fig6",
            hi,
            "fig6",
            lo,
            1.5,
            3.0};
  if (id == "C2")
    return {"C2",
            "critical angle up by about an order of magnitude",
            "\"the increasing of the value of the limit strain (critical value of bending angle in "
            "considered test) and fracture energy by an order of magnitude\"",
            kAngle,
            "fig6",
            hi,
            "fig6",
            lo,
            5.0,
            20.0};
  if (id == "C3")
    return {"C3",
            "fracture energy up by about an order of magnitude",
            "\"fracture energy of composites with high-strength interface boundaries increases by "
            "an order of magnitude\"",
            kEnergy,
            "fig6",
            hi,
            "fig6",
            lo,
            5.0,
            20.0};
  if (id == "C6")
    return {"C6",
            "wide zones lower the interface stress gradient 2-3x",
            "\"two-threefold decrease in the value of stress gradient on the \"fuzzy\" (wide) "
            "interphase boundaries (Fig. 8)\"",
            "gradient_path_max_median_MPa_per_um",
            "fig8",
            narrow,
            "fig8",
            wide,
            2.0,
            3.0};
  if (id == "C8")
    return {"C8",
            "wide zones raise the hardening slope by 30-40 %",
            "\"the appearance of relatively wide transition zones at the interfaces (Fig. 4) leads "
            "to an increase in the slope of the hardening curve by up to 30-40%\"",
            "hardening_slope_per_deg",
            "fig8",
            wide,
            "fig8",
            narrow,
            1.25,
            1.45};
  throw std::out_of_range("no ratio claim '" + id + "'");
}

RatioClaim wide_over_narrow_claim(const std::string& metric) {
  RatioClaim c;
  c.id = "C7";
  c.title = "wide zones raise strength, deformation and energy";
  c.paper =
      "\"a sharp increase in the strength and deformation characteristics of the composite, "
      "as well as the fracture energy\"";
  c.metric = metric;
  c.low = 1.0;
  c.high = kInf;
  return c;
}

json evaluate_ratio_claim(const RatioClaim& spec, const Parts& parts) {
  const PointSample a = sample_at(parts, spec.num_part, spec.num_point, spec.metric);
  const PointSample b = sample_at(parts, spec.den_part, spec.den_point, spec.metric,
                                  spec.same_seeds ? &a.seeds : nullptr);
  Judgement j = judge_ratio(a, b, spec.low, spec.high);
  const long cracked = a.cracked_gradient_runs + b.cracked_gradient_runs;
  if (cracked > 0)
    j.hints.push_back(std::to_string(cracked) +
                      " run(s) had broken bonds before the comparison angle: not the pre-fracture "
                      "state");
  json c = claim_head(spec.id, spec.title, spec.paper, ratio_quantity(spec));
  c["points"] = {point_json(a), point_json(b)};
  put_judgement(c, j, spec.low, spec.high);
  return c;
}

json evaluate_mode_change_claim(const Parts& parts, const std::string& part,
                                const std::string& key) {
  json c = claim_head(
      "C4", "mode change from interfacial to matrix cracking at or somewhat above sigma_NiCr",
      "\"In the \"intermediate\" range of interface strength (sigma_i^bound is equal to or "
      "somewhat greater than the value of strength of the binder) character of the composite "
      "failure changes from \"interfacial\" type to a \"matrix\" type\"",
      "mean interface_share (Drucker-Prager interface breaks / all breaks) at every " + key +
          " of part " + part + ", Student-t 95 % interval clipped to [0, 1]");
  c["shares"] = json::array();
  c["value"] = nullptr;
  c["interval"] = nullptr;
  c["criterion"] = {{"low", nullptr},
                    {"high", nullptr},
                    {"text",
                     "share interval above 0.5 at every ratio <= 0.7, below 0.5 at "
                     "every ratio >= 1.6"}};
  std::vector<std::string> hints;
  std::vector<Verdict> vs;
  bool low_side = false, high_side = false;
  std::string first_below;
  const auto it = parts.find(part);
  if (it == parts.end()) hints.push_back("part " + part + " missing");
  if (it != parts.end()) {
    for (const auto& [ratio, text] : it->second.distinct_numbers(key)) {
      const PointSample s = sample_at(parts, part, {{key, text}}, kShare);
      const bool lo = ratio <= 0.7 + 1e-9, hi = ratio >= 1.6 - 1e-9;
      const Judgement j = lo ? judge_share(s, 0.5, 1.0) : judge_share(s, 0.0, 0.5);
      json row = point_json(s);
      row["ratio"] = ratio;
      row["interval"] = interval_json(j.interval);
      row["side"] = lo   ? "interfacial expected (share above 0.5)"
                    : hi ? "matrix expected (share below 0.5)"
                         : "intermediate (not judged)";
      if (lo || hi) {
        row["verdict"] = verdict_name(j.verdict);
        vs.push_back(j.verdict);
        if (j.verdict != Verdict::reproduced)
          hints.push_back(
              "ratio " + text + ": " +
              (j.hints.empty() ? std::string(verdict_name(j.verdict)) : joined(j.hints, ", ")));
      }
      low_side |= lo, high_side |= hi;
      if (first_below.empty() && j.interval.defined && j.interval.high < 0.5) {
        first_below = text;
        c["value"] = ratio;
      }
      c["shares"].push_back(row);
    }
    if (!low_side) hints.push_back("no ratio <= 0.7 in part " + part);
    if (!high_side) hints.push_back("no ratio >= 1.6 in part " + part);
  }
  // A side that contradicts the claim does so on its own; reproduced needs both sides.
  Verdict v = all_of(vs);
  if (v == Verdict::reproduced && !(low_side && high_side)) v = Verdict::not_resolved;
  c["first_ratio_below_half"] = first_below.empty() ? json(nullptr) : json(first_below);
  c["verdict"] = verdict_name(v);
  c["hint"] = joined(hints);
  c["ours"] = first_below.empty() ? std::string("no ratio with its share interval below 0.5")
                                  : "share interval first below 0.5 at ratio " + first_below;
  if (v != Verdict::reproduced) c["reason"] = "";
  return c;
}

json evaluate_intact_interface_claim(const Parts& parts, const std::string& part,
                                     const std::string& key, const std::string& ratio) {
  json c = claim_head("C5", "interfaces intact at 2.5 sigma_NiCr",
                      "\"the cracks are formed and distributed in the matrix, bypassing "
                      "interphase boundaries, while interface zones remain virtually intact\"",
                      "mean interface_share at " + key + " " + ratio + " of part " + part +
                          ", Student-t 95 % interval clipped to [0, 1]");
  const PointSample s = sample_at(parts, part, {{key, ratio}}, kShare);
  const Judgement j = judge_share(s, 0.0, 0.1);
  c["points"] = {point_json(s)};
  put_judgement(c, j, 0.0, 0.1);
  return c;
}

json evaluate_claims(const Parts& parts) {
  json claims = json::array();
  for (const char* id : {"C1", "C2", "C3"})
    claims.push_back(evaluate_ratio_claim(paper_ratio_claim(id), parts));
  claims.push_back(evaluate_mode_change_claim(parts, "fig6", kRatioKey));
  claims.push_back(evaluate_intact_interface_claim(parts, "fig6", kRatioKey, "2.5"));
  claims.push_back(evaluate_ratio_claim(paper_ratio_claim("C6"), parts));
  claims.push_back(c7_claim(parts));
  claims.push_back(evaluate_ratio_claim(paper_ratio_claim("C8"), parts));
  claims.push_back(modified_claim(parts));
  json part_files = json::object();
  for (const auto& [name, table] : parts) part_files[name] = table.origin();
  json missing = json::array();
  for (const auto& name : claim_part_names())
    if (!parts.count(name)) missing.push_back(name);
  return {{"parts", part_files},
          {"missing_parts", missing},
          {"claims", claims},
          {"informational",
           {{"wide_zones", wide_zone_table(parts)},
            {"resolution", resolution_table(parts)},
            {"fig8_resolution", fig8_resolution_table(parts)}}},
          {"rules", "docs/theory/paper-claims.md"}};
}

std::string claims_markdown(const json& doc) {
  std::ostringstream os;
  os << "# The seed paper's claims against this study\n\n"
     << "Each claim's range was fixed before the results (docs/theory/paper-claims.md). Intervals "
        "are 95 %; `>=` marks a lower bound (specimens that had not failed by the angle "
        "limit).\n\n";
  os << "Parts:";
  for (const auto& [name, file] : doc["parts"].items())
    os << " " << name << " = `" << file.get<std::string>() << "`;";
  if (!doc["missing_parts"].empty()) {
    os << " missing:";
    for (const auto& m : doc["missing_parts"]) os << " " << m.get<std::string>();
  }
  os << "\n\n| claim | paper | ours: mean [95 % CI] | criterion | verdict | hint |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& c : doc["claims"])
    os << "| " << md_cell(c["id"].get<std::string>() + " " + c["title"].get<std::string>()) << " | "
       << md_cell(c["paper"].get<std::string>()) << " | " << md_cell(c["ours"].get<std::string>())
       << " | " << md_cell(c["criterion"]["text"].get<std::string>()) << " | **"
       << c["verdict"].get<std::string>() << "** | " << md_cell(c["hint"].get<std::string>())
       << " |\n";

  for (const auto& c : doc["claims"]) {
    if (c["id"] == "C4" && !c["shares"].empty()) {
      os << "\n## C4: the interface share at every strength ratio\n\n"
         << "| ratio | share mean [95 % CI] | side | verdict |\n|---|---|---|---|\n";
      for (const auto& r : c["shares"]) {
        std::string ci = r["mean"].is_null() ? "-" : fmt(r["mean"].get<double>());
        if (!r["interval"].is_null())
          ci += " [" + fmt(r["interval"][0].get<double>()) + ", " +
                fmt(r["interval"][1].get<double>()) + "]";
        ci += " (n = " + std::to_string(r["n"].get<long>()) + ")";
        os << "| " << r["point"].begin().value().get<std::string>() << " | " << ci << " | "
           << r["side"].get<std::string>() << " | " << r.value("verdict", "-") << " |\n";
      }
    }
    if (c["id"] == "M" && !c["sub_results"].empty()) {
      os << "\n## Modified surface layer / original (fig6 at ratio 1.0, same seeds)\n\n"
         << "No number in the paper: informational.\n\n"
         << "| point | strength | critical angle | fracture energy | hint "
            "|\n|---|---|---|---|---|\n";
      for (const auto& r : c["sub_results"]) {
        std::string point, hints;
        for (const auto& [k, v] : r["point"].items())
          point += (point.empty() ? "" : ", ") + short_key(k) + " = " + v.get<std::string>();
        os << "| " << point;
        for (const auto& [metric, name] : three_metrics()) {
          os << " | " << r[metric]["ours"].get<std::string>();
          const std::string h = r[metric]["hint"];
          if (!h.empty() && hints.find(h) == std::string::npos)
            hints += (hints.empty() ? "" : "; ") + h;
        }
        os << " | " << md_cell(hints) << " |\n";
      }
    }
  }

  os << "\n## Wide over narrow at every zone (informational; C7 is linear 0.8 um at 0.7)\n\n"
     << "Ratio of means wide / narrow (fig6 at the same strength ratio) [95 % CI]; the verdict "
        "against 'above 1' in brackets.\n\n"
     << "| zone | strength ratio | strength | critical angle | fracture energy |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& r : doc["informational"]["wide_zones"]) {
    os << "| " << r["zone"].get<std::string>() << " | " << r["strength_ratio"].get<std::string>();
    for (const auto& [metric, name] : three_metrics()) {
      const json& s = r[metric];
      os << " | " << s["ours"].get<std::string>() << " (" << s["verdict"].get<std::string>() << ")";
    }
    os << " |\n";
  }
  // What is missing, said once under the table (the cells' other hints stay in claims.json).
  std::vector<std::string> notes;
  for (const auto& r : doc["informational"]["wide_zones"])
    for (const auto& [metric, name] : three_metrics())
      for (const auto& h : split_hints(r[metric]["hint"].get<std::string>()))
        if ((h.rfind("part ", 0) == 0 || h.rfind("no complete run", 0) == 0) &&
            std::find(notes.begin(), notes.end(), h) == notes.end())
          notes.push_back(h);
  if (!notes.empty()) os << "\n" << joined(notes) << ".\n";

  const json& f8 = doc["informational"]["fig8_resolution"];
  os << "\n## C6 and C8 against the automaton size (informational)\n\n";
  if (f8.contains("hint")) {
    os << f8["hint"].get<std::string>() << ".\n";
  } else {
    os << "Part fig8_resolution: the pre-fracture state at each d; the claims' quantities and "
          "ranges.\n\n| d, um | C6 gradient narrow/wide [95 % CI] | C6 verdict | C8 hardening "
          "slope wide/narrow [95 % CI] | C8 verdict |\n|---|---|---|---|---|\n";
    for (const auto& r : f8["rows"])
      os << "| " << fmt(r["automaton_size_um"].get<double>()) << " | "
         << md_cell(r["C6"]["ours"].get<std::string>()) << " | "
         << r["C6"]["verdict"].get<std::string>() << " | "
         << md_cell(r["C8"]["ours"].get<std::string>()) << " | "
         << r["C8"]["verdict"].get<std::string>() << " |\n";
  }

  const json& res = doc["informational"]["resolution"];
  os << "\n## Resolution (informational)\n\n";
  if (res.contains("hint")) {
    os << res["hint"].get<std::string>() << ".\n";
  } else {
    os << "Mean [95 % CI] per automaton size; change from the coarsest size [95 % CI].\n\n"
       << "| d, um | strength | critical angle | fracture energy |\n|---|---|---|---|\n";
    for (const auto& r : res["rows"]) {
      os << "| " << fmt(r["automaton_size_um"].get<double>());
      for (const auto& [metric, name] : three_metrics()) {
        const json& m = r[metric];
        os << " | " << mean_ci_text(m);
        if (!m["change_from_coarsest"].is_null()) {
          os << ", change " << fmt(100.0 * m["change_from_coarsest"].get<double>()) << " %";
          if (!m["change_interval"].is_null())
            os << " [" << fmt(100.0 * m["change_interval"][0].get<double>()) << ", "
               << fmt(100.0 * m["change_interval"][1].get<double>()) << "] %";
        }
      }
      os << " |\n";
    }
  }
  return os.str();
}

}  // namespace cermet::study
