#include "pipeline/report.hpp"

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iterator>

#include "cermet/io/build_info.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/install_paths.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "compare/comparison.hpp"
#include "study/plots.hpp"

namespace cermet::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kScript = "make_report.py";

fs::path script_path() { return io::report_scripts_dir() / kScript; }

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// A path if the file exists, else null (the report leaves out what a run did not make).
json existing(const fs::path& p) { return fs::exists(p) ? json(p.string()) : json(nullptr); }

/// The first file in `dir` whose name starts with `prefix` (the MCA names its stress map by the
/// comparison angle), else null.
json first_matching(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  return names.empty() ? json(nullptr) : json(names.front());
}

/// What the report shows of one run: its program, version, size and cost, and the few results a
/// reader looks for first.
json run_digest(const fs::path& dir) {
  if (!fs::exists(dir / "summary.json")) return nullptr;
  const json s = compare::read_json(dir / "summary.json");
  json d = {{"program", s.value("program", "")},
            {"version", s.value("version", "")},
            {"wall_time_s", s.value("wall_time_s", 0.0)}};
  const auto pick = [&](const char* name, const char* pointer) {
    const json::json_pointer p(pointer);
    if (s.contains(p)) d[name] = s.at(p);
  };
  pick("automata", "/model/automata");
  pick("rows", "/model/rows");
  pick("steps", "/steps");
  pick("stop_reason", "/stop_reason");
  pick("comparison_angle_deg", "/results/comparison_state/bending_angle_deg");
  pick("strength_normalized", "/results/strength_normalized");
  pick("apparent_modulus_GPa", "/results/apparent_modulus_GPa");
  pick("dofs", "/results/bending/discretisation/dofs");
  pick("dofs", "/results/rve/main/discretisation/dofs");
  pick("cell_size_um", "/results/bending/discretisation/cell_size_um");
  pick("cell_size_um", "/results/rve/main/discretisation/cell_size_um");
  pick("newton_iterations", "/results/bending/timings/newton_iterations");
  pick("newton_iterations", "/results/rve/main/timings/newton_iterations");
  pick("fe_final", "/results/bending/final");
  pick("beam_theory", "/results/bending/beam_theory");
  pick("tic_fraction", "/results/tic_fraction");
  pick("particles", "/results/particles/count");
  return d;
}

}  // namespace

std::string report_script_text() {
  std::ifstream in(script_path(), std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

json write_report(const ReportInputs& in, const fs::path& dir) {
  io::StagedOutput out(dir);
  const fs::path o = in.out_dir;
  json runs = json::object(), files = json::object();
  for (const auto& [stage, record] : in.records.items()) {
    for (const auto& r : record.value("runs", json::array())) {
      const std::string name = r.value("name", "");
      if (name == ".") continue;
      runs[stage][name] = run_digest(o / stage / name);
    }
  }
  // The data behind each picture, by interface kind.
  for (const char* k : {"narrow", "wide"}) {
    json f = {
        {"phase_map_png", existing(o / "structure" / k / "phase_map.png")},
        {"phase_map_h5", existing(o / "structure" / k / "phase_map.h5")},
        {"rve_map_png", existing(o / "structure" / (std::string(k) + "_rve") / "phase_map.png")},
        {"rve_map_h5", existing(o / "structure" / (std::string(k) + "_rve") / "phase_map.h5")},
        {"fields_csv", existing(o / "compare" / k / "fields.csv")},
        {"mca_series_csv", existing(o / "mca" / ("bending_" + std::string(k)) / "series.csv")},
        {"mca_stress_png",
         first_matching(o / "mca" / ("bending_" + std::string(k)), "stress_intensity_")},
        {"mca_comparison_csv",
         existing(o / "mca" / ("bending_" + std::string(k)) / "stress_at_comparison_angle.csv")},
        {"fe_load_curve_csv",
         existing(o / "fe" / ("bending_" + std::string(k)) / "load_curve.csv")},
        {"mca_stiffness_series_csv",
         existing(o / "mca" / ("stiffness_" + std::string(k)) / "series.csv")},
        {"fe_beam_load_curve_csv",
         existing(o / "fe" / ("beam_" + std::string(k)) / "load_curve.csv")},
        {"mca_rve_series_csv", existing(o / "mca" / ("rve_" + std::string(k)) / "series.csv")},
        {"fe_rve_curve_csv", existing(o / "fe" / ("rve_" + std::string(k)) / "rve_curve.csv")}};
    bool any = false;
    for (const auto& [key, v] : f.items()) any |= !v.is_null();
    if (any) files[k] = f;
  }
  files["mixing_csv"] = existing(o / "mixture" / "mixing.csv");
  // Fig. 6 when a sweep is part of the run (cermet-study writes sweep.csv and fig6a/b).
  const fs::path sweep = in.sweep ? *in.sweep : o / "sweep";
  if (fs::exists(sweep / "sweep.csv"))
    files["sweep"] = {{"dir", sweep.string()},
                      {"sweep_csv", existing(sweep / "sweep.csv")},
                      {"fig6a_png", existing(sweep / "fig6a.png")},
                      {"fig6b_png", existing(sweep / "fig6b.png")}};

  json stages = json::object();
  for (const auto& [stage, r] : in.records.items())
    stages[stage] = {{"hash", r.value("hash", "")},
                     {"reused", r.value("reused", false)},
                     {"wall_time_s", r.value("wall_time_s", 0.0)},
                     {"version", r.value("version", "")}};
  const json comparison =
      in.records.contains("compare") ? in.records["compare"]["results"] : json(nullptr);
  json report = {
      {"title", "cermet: MCA-FE cross-validation of a TiC-NiCr cermet in three-point bending"},
      {"generated_utc", utc_now()},
      {"version", io::version_string()},
      {"build", io::to_json(io::build_info())},
      {"out_dir", o.string()},
      {"scene_file", in.params->scene_file().string()},
      {"scene_resolved_ini", in.params->to_ini()},
      {"inputs", in.params->to_json()},
      {"stages", stages},
      {"materials",
       in.records.contains("mixture") ? in.records["mixture"]["results"] : json(nullptr)},
      {"structure",
       in.records.contains("structure") ? in.records["structure"]["results"] : json(nullptr)},
      {"runs", runs},
      {"comparison", comparison},
      {"checks", comparison.is_null() ? json::array() : comparison.value("checks", json::array())},
      {"files", files}};
  const fs::path report_json = out.file("report.json");
  io::write_text_atomically(report_json, report.dump(2) + "\n");

  // The plots and the HTML; the script finds the data through report.json's "files".
  const study::PlotOutcome made =
      study::run_plot_script(kScript, {report_json.string(), out.staging_dir().string()});
  const bool html = fs::exists(out.staging_dir() / "report.html");
  if (!html)
    throw std::runtime_error("report: " +
                             (made.note.empty() ? std::string("no report.html") : made.note));
  json results = {{"report_html", (dir / "report.html").string()},
                  {"report_json", (dir / "report.json").string()},
                  {"plots", made.made},
                  {"note", made.note}};
  json summary = io::summary_header("cermet-pipeline report", 0.0, 1);
  summary["results"] = results;
  out.commit(summary);
  return results;
}

}  // namespace cermet::pipeline
