#include "pipeline/pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>

#include "cermet/fe/fe_run.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/input_file.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mixture/area_fractions.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cermet/mixture/mixing.hpp"
#include "cermet/mixture/phase_map_io.hpp"
#include "cermet/structure/structure_parameters.hpp"
#include "compare/checks.hpp"
#include "compare/comparison.hpp"
#include "pipeline/config.hpp"
#include "pipeline/derived_inputs.hpp"
#include "pipeline/jobs.hpp"
#include "pipeline/report.hpp"
#include "pipeline/scene_text.hpp"
#include "pipeline/stage_store.hpp"

namespace cermet::pipeline {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

/// cermet-structure's keys (its main declares exactly these two sets).
static void declare_structure_program(io::ParameterSchema& s) {
  structure::declare_structure_parameters(s);
  mixture::declare_material_law_parameters(s);
}

void declare_pipeline_parameters(io::ParameterSchema& s) {
  declare_structure_program(s);
  mca::declare_scene_parameters(s);
  fe::declare_fe_parameters(s);
  declare_pipeline_keys(s);
}

namespace {

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// One run of a stage: a child process of a contract executable with its own scene.
struct RunSpec {
  std::string name;     ///< its folder under the stage
  std::string program;  ///< cermet-structure | cermet-mca | cermet-fe
  Overrides overrides;
  std::vector<std::string> after;  ///< runs of the same stage that must finish first
  std::function<void()> prepare;   ///< writes inputs derived from those runs
};

/// What a stage does: runs, then in-process work (`finish`, returns the stage's results).
struct StagePlan {
  std::vector<RunSpec> runs;
  std::string inputs;  ///< text of what the in-process work reads, for the hash
  std::vector<std::string> in_process_outputs;  ///< folders (under the stage) with a summary.json
  std::function<json(const StageStore&)> finish;
};

class Driver {
 public:
  Driver(const io::Parameters& params, const PipelineOptions& options)
      : params_(params), options_(options), config_(read_config(params)) {
    declare_structure_program(structure_schema_);
    mca::declare_scene_parameters(mca_schema_);
    fe::declare_fe_parameters(fe_schema_);
    bin_dir_ = options.bin_dir.empty() ? executable_dir() : options.bin_dir;
    out_ = fs::absolute(options.out).lexically_normal();
    specimen_ = scene::read_specimen(params);
  }

  json run();

 private:
  void say(const std::string& line) const {
    if (!options_.quiet) std::fprintf(stderr, "cermet-pipeline: %s\n", line.c_str());
  }
  const io::ParameterSchema& schema_of(const std::string& program) const {
    return program == "cermet-structure" ? structure_schema_
           : program == "cermet-mca"     ? mca_schema_
                                         : fe_schema_;
  }
  fs::path stage_dir(const std::string& stage) const { return out_ / stage; }
  fs::path run_dir(const std::string& stage, const std::string& run) const {
    return out_ / stage / run;
  }
  std::string scene_of(const std::string& stage, const RunSpec& r) const {
    return program_scene(params_, schema_of(r.program), r.overrides,
                         "cermet-pipeline, stage " + stage + ", run " + r.name + "\n" + r.program +
                             " --scene " +
                             (stage_dir(stage) / "scenes" / (r.name + ".ini")).string() +
                             " --out " + run_dir(stage, r.name).string());
  }

  StagePlan plan(const std::string& stage);
  json run_stages();  ///< run() without its clean-up on input errors
  StagePlan plan_mixture();
  StagePlan plan_structure();
  StagePlan plan_mca();
  StagePlan plan_fe();
  StagePlan plan_compare();
  StagePlan plan_report();

  json execute(const std::string& stage, const StagePlan& plan, const std::string& hash);

  const io::Parameters& params_;
  PipelineOptions options_;
  Config config_;
  io::ParameterSchema structure_schema_, mca_schema_, fe_schema_;
  fs::path bin_dir_, out_;
  scene::Specimen specimen_;
  json records_ = json::object();  ///< stage → its record (run or reused)
  std::string chain_;              ///< "stage:hash" of the stages so far
};

// ------------------------------------------------------------------------------------ stages ---

StagePlan Driver::plan(const std::string& stage) {
  if (stage == "mixture") return plan_mixture();
  if (stage == "structure") return plan_structure();
  if (stage == "mca") return plan_mca();
  if (stage == "fe") return plan_fe();
  if (stage == "compare") return plan_compare();
  return plan_report();
}

// The materials and the mixing law a graded zone follows (docs/theory/materials.md §3), as a table
// over c.
StagePlan Driver::plan_mixture() {
  StagePlan p;
  // The material files enter the stage's fingerprint: read as inputs (regular files of bounded
  // size, io/input_file.hpp), so a device or a folder is a one-line input error here too.
  const auto material_text = [this](const std::string& key) {
    return io::read_input_text(params_.path(key), params_.origin(key), key, "an INI file",
                               io::kMaxTextInputBytes);
  };
  p.inputs = params_.canonical({"materials.", "nano.", "interface."}) +
             material_text("materials.binder") + material_text("materials.ceramic");
  // Parsed now too, while planning: a malformed material file leaves nothing in --out.
  (void)mixture::read_material_law(params_);
  p.in_process_outputs = {"."};
  p.finish = [this](const StageStore& store) {
    const mixture::MaterialLaw law = mixture::read_material_law(params_);
    io::StagedOutput out(store.dir());
    std::ofstream csv(out.file("mixing.csv"));
    csv << "tic_fraction,E_GPa,poisson_ratio,density_kg_per_m3,yield_stress_MPa,"
           "tangent_modulus_GPa,ultimate_strain,tensile_strength_MPa\n";
    for (int k = 0; k <= 20; ++k) {
      const double c = k / 20.0;
      const auto m = law.at(c >= 1.0 ? mixture::Phase::TiC : mixture::Phase::Transition, c, 0.0);
      const auto fin = [](double v) { return std::isfinite(v) ? num(v) : std::string(); };
      csv << c << ',' << m->youngs_modulus_Pa * 1e-9 << ',' << m->poisson_ratio << ','
          << m->density_kg_per_m3 << ',' << fin(m->yield_stress_Pa * 1e-6) << ','
          << m->tangent_modulus_Pa * 1e-9 << ',' << fin(m->ultimate_strain) << ','
          << m->tensile_strength_Pa() * 1e-6 << '\n';
    }
    csv.close();
    json results = {{"binder", mixture::to_json(law.binder)},
                    {"ceramic", mixture::to_json(law.ceramic)},
                    {"interface_strength_ratio", law.interface.strength_ratio_to_binder},
                    {"mixing_law",
                     "p(c) = (1 - c) p_binder + c p_ceramic (docs/theory/materials.md section 3)"},
                    {"files", {"mixing.csv"}}};
    json summary = io::summary_header("cermet-pipeline mixture", 0.0, 1);
    summary["results"] = results;
    out.commit(summary);
    return results;
  };
  return p;
}

StagePlan Driver::plan_structure() {
  StagePlan p;
  for (const auto& k : config_.interfaces)
    p.runs.push_back({k, "cermet-structure", {{"interface.kind", k}}, {}, {}});
  if (config_.rve) {
    p.inputs = params_.canonical({"rve.window_um"});
    for (const auto& k : config_.interfaces) p.in_process_outputs.push_back(k + "_rve");
  }
  p.finish = [this](const StageStore& store) {
    json results = json::object();
    for (const auto& k : config_.interfaces) {
      json r =
          compare::read_json(store.dir() / k / "summary.json").value("results", json::object());
      results[k] = {{"phase_map", (store.dir() / k / "phase_map.h5").string()},
                    {"picture", (store.dir() / k / "phase_map.png").string()},
                    {"structure", r}};
      if (!config_.rve) continue;
      // The RVE window as a map of its own: the MCA uniaxial run and the FE homogenisation take
      // the very same pixels.
      const auto map = mixture::read_phase_map_hdf5(store.dir() / k / "phase_map.h5");
      const auto window = crop_phase_map(map, config_.rve_window_um);
      io::StagedOutput out(store.dir() / (k + "_rve"));
      mixture::write_phase_map_hdf5(window, out.file("phase_map.h5"));
      mixture::write_phase_map_png(window, out.file("phase_map.png"));
      json summary = io::summary_header("cermet-pipeline structure window", 0.0, 1);
      summary["results"] = {{"window", window.generator},
                            {"tic_area_fraction", window.tic_area_fraction()},
                            {"area_fractions", mixture::to_json(mixture::area_fractions(window))},
                            {"nx", window.nx},
                            {"ny", window.ny}};
      out.commit(summary);
      results[k + "_rve"] = {{"phase_map", (store.dir() / (k + "_rve") / "phase_map.h5").string()},
                             {"picture", (store.dir() / (k + "_rve") / "phase_map.png").string()},
                             {"window", summary["results"]}};
    }
    return results;
  };
  return p;
}

StagePlan Driver::plan_mca() {
  StagePlan p;
  const fs::path maps = stage_dir("structure");
  const double window_max = config_.stiffness_window_deg[1];
  for (const auto& k : config_.interfaces) {
    const std::string map = (maps / k / "phase_map.h5").string();
    // The pre-fracture state at the comparison angle, as the scene's [effects] ask.
    p.runs.push_back({"bending_" + k,
                      "cermet-mca",
                      {{"scene.kind", "bending"},
                       {"mca.material", "map"},
                       {"mca.phase_map", map},
                       {"interface.kind", k}},
                      {},
                      {}});
    if (config_.multiscale)
      // The initial bending stiffness: elastic, no fracture (the "before the first break" branch
      // of a plastic run ends at ~0.2°, an eighth of the specimen's ringing period at this speed;
      // the elastic run gives the same initial slope over a window long enough to average it).
      p.runs.push_back({"stiffness_" + k,
                        "cermet-mca",
                        {{"scene.kind", "bending"},
                         {"mca.material", "map"},
                         {"mca.phase_map", map},
                         {"interface.kind", k},
                         {"effects.plasticity", "false"},
                         {"effects.fracture", "false"},
                         {"bending.max_angle_deg", num(window_max + 0.05)},
                         {"bending.comparison_angle_deg", num(window_max)},
                         {"bending.snapshot_angles_deg", num(window_max)},
                         {"output.snapshots", "0"}},
                        {},
                        {}});
    if (config_.rve) {
      const auto map_px =
          window_pixels(params_.real("structure.pixel_um") * 1e-6, config_.rve_window_um);
      const double px_um = params_.real("structure.pixel_um");
      Overrides o = {{"scene.kind", "uniaxial"},
                     {"mca.material", "map"},
                     {"mca.phase_map", (maps / (k + "_rve") / "phase_map.h5").string()},
                     {"interface.kind", k},
                     {"specimen.width_um", num(map_px[2] * px_um)},
                     {"specimen.height_um", num(map_px[3] * px_um)},
                     {"uniaxial.max_strain", num(params_.real("rve.max_strain"))},
                     // The FE RVE does not break bonds; the hardening slopes compare the same
                     // physics.
                     {"effects.fracture", "false"}};
      if (config_.rve_plasticity) o["effects.plasticity"] = "true";
      if (config_.rve_automaton_size_um)
        o["mca.automaton_size_um"] = num(*config_.rve_automaton_size_um);
      p.runs.push_back({"rve_" + k, "cermet-mca", o, {}, {}});
    }
  }
  return p;
}

StagePlan Driver::plan_fe() {
  StagePlan p;
  const fs::path maps = stage_dir("structure"), mca_dir = stage_dir("mca"),
                 inputs = stage_dir("fe") / "inputs";
  for (const auto& k : config_.interfaces) {
    const fs::path points = inputs / (k + "_points.csv");
    const fs::path mca_state = mca_dir / ("bending_" + k) / "stress_at_comparison_angle.csv";
    p.runs.push_back({"bending_" + k,
                      "cermet-fe",
                      {{"fe.problem", "bending"},
                       {"fe.phase_map", (maps / k / "phase_map.h5").string()},
                       {"fe.sample_points", points.string()},
                       {"fe.compare_phase_map", std::nullopt},
                       {"rve.window_um", std::nullopt}},
                      {},
                      [mca_state, points] { write_sample_points(mca_state, points); }});
    if (!config_.rve) continue;
    p.runs.push_back({"rve_" + k,
                      "cermet-fe",
                      {{"fe.problem", "rve"},
                       {"fe.phase_map", (maps / (k + "_rve") / "phase_map.h5").string()},
                       {"fe.compare_phase_map", std::nullopt},
                       {"fe.sample_points", std::nullopt},
                       {"rve.window_um", std::nullopt},
                       {"rve.elastic_stiffness", "true"}},
                      {},
                      {}});
    if (config_.rve_plasticity) p.runs.back().overrides["effects.plasticity"] = "true";
    if (!config_.multiscale) continue;
    const BeamGeometry beam = multiscale_beam(
        specimen_, params_.real("mca.automaton_size_um") * 1e-6, config_.multiscale_mca_height);
    const fs::path material = inputs / (k + "_effective_material.ini");
    const fs::path rve_summary = run_dir("fe", "rve_" + k) / "summary.json";
    const int steps = std::max(4, int(std::lround(config_.stiffness_window_deg[1] / 0.2)));
    p.runs.push_back(
        {"beam_" + k,
         "cermet-fe",
         {{"fe.problem", "bending"},
          {"fe.phase_map", std::nullopt},
          {"fe.compare_phase_map", std::nullopt},
          {"fe.sample_points", std::nullopt},
          {"rve.window_um", std::nullopt},
          {"fe.homogeneous_phase", "binder"},
          {"fe.homogeneous_pixel_um", num(beam.pixel_m * 1e6)},
          {"fe.refinement", "0"},
          {"fe.load_steps", std::to_string(steps)},
          {"fe.output_fields", "false"},
          {"materials.binder", material.string()},
          {"effects.plasticity", "false"},
          {"specimen.width_um", num(beam.width_m * 1e6)},
          {"specimen.height_um", num(beam.height_m * 1e6)},
          {"bending.comparison_angle_deg", num(config_.stiffness_window_deg[1])}},
         {"rve_" + k},
         [this, rve_summary, material] {
           const auto law = mixture::read_material_law(params_);
           const auto e = effective_elasticity(compare::read_json(rve_summary), specimen_.plane);
           fs::create_directories(material.parent_path());
           io::write_text_atomically(material, effective_material_ini(e, law.binder, law.ceramic));
         }});
  }
  return p;
}

StagePlan Driver::plan_compare() {
  StagePlan p;
  p.inputs = params_.canonical(
      {"compare.", "pipeline.", "specimen.", "bending.", "mca.automaton", "rve.", "effects."});
  p.in_process_outputs = {"."};
  p.finish = [this](const StageStore& store) {
    const fs::path mca = stage_dir("mca"), fe = stage_dir("fe");
    const Tolerances& tol = config_.tolerances;
    io::StagedOutput out(store.dir());
    json results = json::object(), checks = json::array();
    json bending = json::object();
    for (const auto& k : config_.interfaces) {
      bending[k] = compare::compare_bending(mca / ("bending_" + k), fe / ("bending_" + k),
                                            stage_dir("structure") / k / "phase_map.h5",
                                            config_.bending, out.staging_dir() / k);
      bending[k]["files"]["fields"] = k + "/fields.csv";
      compare::add_bending_checks(checks, k, bending[k], tol,
                                  num(params_.real("compare.smoothing_length_d")),
                                  params_.boolean("effects.plasticity"));
    }
    results["bending"] = bending;
    if (bending.contains("narrow") && bending.contains("wide")) {
      results["interface_gradient_ratio"] =
          compare::interface_gradient_ratios(bending["narrow"], bending["wide"]);
      compare::add_gradient_ratio_checks(checks, results["interface_gradient_ratio"], tol);
    }
    if (config_.rve) {
      json rve = json::object();
      compare::RveComparisonSettings rs;
      rs.slope_fit_from_strain =
          params_.real("rve.slope_fit_start") * params_.real("rve.max_strain");
      for (const auto& k : config_.interfaces) {
        rve[k] = compare::compare_rve(mca / ("rve_" + k), fe / ("rve_" + k), rs);
        compare::add_rve_checks(checks, k, rve[k], tol);
      }
      if (rve.contains("narrow") && rve.contains("wide")) {
        const auto slope = [&](const char* k, const char* who) {
          const auto v = rve[k]["hardening_slope_GPa"][who];
          return v.is_number() ? v.get<double>() : NAN;
        };
        rve["hardening_slope_ratio_wide_to_narrow"] = {
            {"mca", slope("wide", "mca") / slope("narrow", "mca")},
            {"fe", slope("wide", "fe") / slope("narrow", "fe")},
            {"paper", "wide zones raise the hardening slope 30-40 % (reported, not checked)"}};
      }
      results["rve"] = rve;
    }
    if (config_.multiscale) {
      json ms = json::object();
      for (const auto& k : config_.interfaces) {
        ms[k] = compare::compare_stiffness(mca / ("stiffness_" + k), fe / ("beam_" + k),
                                           config_.stiffness_window_deg[0],
                                           config_.stiffness_window_deg[1]);
        const BeamGeometry beam = multiscale_beam(
            specimen_, params_.real("mca.automaton_size_um") * 1e-6, config_.multiscale_mca_height);
        ms[k]["beam"] = {{"height_um", beam.height_m * 1e6},
                         {"width_um", beam.width_m * 1e6},
                         {"pixel_um", beam.pixel_m * 1e6},
                         {"mca_rows", beam.mca_rows},
                         {"height_rule", config_.multiscale_mca_height
                                             ? "the MCA specimen's effective height (n - 1/3) "
                                               "(sqrt 3/2) d"
                                             : "specimen.height_um"}};
        const auto e = effective_elasticity(compare::read_json(fe / ("rve_" + k) / "summary.json"),
                                            specimen_.plane);
        ms[k]["effective_medium"] = {
            {"E_GPa", e.youngs_modulus_Pa * 1e-9},
            {"poisson_ratio", e.poisson_ratio},
            {"shear_modulus_rve_GPa", e.shear_modulus_rve_Pa * 1e-9},
            {"shear_modulus_isotropic_GPa", e.shear_modulus_isotropic_Pa * 1e-9}};
        compare::add_multiscale_check(checks, k, ms[k], tol);
      }
      results["multiscale"] = ms;
    }
    results["checks"] = checks;
    json summary = io::summary_header("cermet-pipeline compare", 0.0, 1);
    summary["results"] = results;
    out.commit(summary);
    return results;
  };
  return p;
}

StagePlan Driver::plan_report() {
  StagePlan p;
  p.inputs = params_.canonical({"pipeline."}) + report_script_text();
  p.in_process_outputs = {"."};
  p.finish = [this](const StageStore& store) {
    ReportInputs in;
    in.out_dir = out_;
    in.params = &params_;
    in.records = records_;
    in.sweep = config_.sweep;
    return write_report(in, store.dir());
  };
  return p;
}

// ---------------------------------------------------------------------------------- driver -----

json Driver::execute(const std::string& stage, const StagePlan& plan, const std::string& hash) {
  const StageStore store(out_, stage);
  const auto start = Clock::now();
  // An MCA run a signal stopped left its checkpoint in its folder: it is kept through the reset
  // (moved beside the stage and back), and cermet-mca --resume continues from it — or, when the
  // stage's inputs changed since, refuses it and starts afresh.
  std::vector<std::pair<fs::path, fs::path>> kept;  // (checkpoint, parked)
  for (const auto& r : plan.runs) {
    const fs::path checkpoint = run_dir(stage, r.name) / "checkpoint.h5";
    std::error_code ec;
    if (r.program != "cermet-mca" || !fs::is_regular_file(checkpoint, ec)) continue;
    const fs::path parked = out_ / ("." + stage + "_" + r.name + ".checkpoint.h5");
    fs::rename(checkpoint, parked, ec);
    if (!ec) kept.emplace_back(checkpoint, parked);
  }
  store.reset();
  for (const auto& [checkpoint, parked] : kept) {
    std::error_code ec;
    fs::create_directories(checkpoint.parent_path(), ec);
    fs::rename(parked, checkpoint, ec);
  }
  const fs::path scenes = store.dir() / "scenes", logs = store.dir() / "logs";
  std::vector<Job> jobs;
  json runs = json::array();
  for (const auto& r : plan.runs) {
    fs::create_directories(scenes);
    const fs::path scene = scenes / (r.name + ".ini");
    io::write_text_atomically(scene, scene_of(stage, r));
    Job j;
    j.name = r.name;
    j.after = r.after;
    j.program = bin_dir_ / r.program;
    j.args = {"--scene", scene.string(), "--out", run_dir(stage, r.name).string(), "--threads",
              "1"};
    if (r.program == "cermet-mca") j.args.push_back("--resume");
    j.log = logs / (r.name + ".log");
    j.prepare = r.prepare;
    jobs.push_back(j);
    runs.push_back({{"name", r.name},
                    {"program", r.program},
                    {"scene", scene.string()},
                    {"log", j.log.string()}});
  }
  if (!jobs.empty()) {
    const auto results = run_jobs(jobs, options_.threads, [&](const std::string& line) {
      say(stage + ":" + line.substr(1));
    });
    for (const auto& res : results) {
      for (auto& r : runs)
        if (r["name"] == res.name) r["wall_time_s"] = res.wall_s, r["exit_code"] = res.exit_code;
      if (res.exit_code == 0) continue;
      const std::string what = stage + "/" + res.name + ": " + res.last_error_line + " (log " +
                               (logs / (res.name + ".log")).string() + ")";
      if (res.exit_code == mca::kExitCheckpointed)
        throw StageInterrupted(what + "; run the same command again to continue it");
      if (res.exit_code == io::kExitInputError) throw io::InputError(what);
      if (res.exit_code == io::kExitNumericalError) throw io::NumericalError(what);
      if (res.exit_code == io::kExitOutputError) throw io::OutputError(what);
      throw std::runtime_error(what + ", exit code " + std::to_string(res.exit_code));
    }
  }
  json results = plan.finish ? plan.finish(store) : json::object();
  for (const auto& name : plan.in_process_outputs)
    runs.push_back({{"name", name}, {"program", "in-process"}});
  json record = {{"stage", stage},
                 {"status", "complete"},
                 {"hash", hash},
                 {"reused", false},
                 {"version", io::version_string()},
                 {"wall_time_s", std::chrono::duration<double>(Clock::now() - start).count()},
                 {"runs", runs},
                 {"results", results}};
  store.commit(record);
  return record;
}

json Driver::run() {
  // An input error leaves no trace of this run when it made the folder: planning errors leave
  // it empty, and an error a stage's program finds (a structure that cannot be generated) leaves
  // only stage folders of this run, which is all the folder holds. An earlier run's folder is
  // never removed; its stage folders stay for reuse.
  const bool created_out = !fs::exists(out_);
  try {
    return run_stages();
  } catch (const io::InputError&) {
    std::error_code ec;
    if (created_out) fs::remove_all(out_, ec);
    throw;
  }
}

json Driver::run_stages() {
  const auto start = Clock::now();
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_))
    throw io::InputError(io::input_message(out_.string(), "--out",
                                           "cannot create the output folder", "a writable folder"));
  fs::remove(out_ / "summary.json", ec);  // a failed run must not leave an earlier summary
  const auto& order = stage_order();
  for (std::size_t s = 0; s < order.size(); ++s) {
    const std::string& stage = order[s];
    const StageStore store(out_, stage);
    if (!config_.listed(stage)) {
      // Not run; a listed later stage that reads it takes its complete earlier outputs.
      std::string needed_by;
      for (const auto& later : config_.stages)
        for (const auto& n : stage_needs(later))
          if (n == stage) needed_by = later;
      json r = store.record();
      if (r.is_null()) {
        if (!needed_by.empty())
          params_.fail("pipeline.stages",
                       "stage " + needed_by + " needs " + stage +
                           ", which is not listed and has "
                           "no complete outputs in " +
                           out_.string(),
                       "list " + stage + " too, or run it into this --out first");
        continue;
      }
      if (needed_by.empty()) continue;
      say(stage + ": not listed; " + needed_by + " reads its earlier outputs in " +
          store.dir().string());
      records_[stage] = r;
      chain_ += stage + ":" + r.value("hash", "") + "\n";
      continue;
    }
    const StagePlan p = plan(stage);
    std::string inputs = "stage " + stage + "\n" + chain_ + p.inputs;
    // The programs that make the outputs are inputs too: a rebuilt program reruns its stages.
    std::set<std::string> programs;
    for (const auto& r : p.runs) programs.insert(r.program);
    if (!p.inputs.empty()) programs.insert("cermet-pipeline");  // in-process work
    for (const auto& name : programs)
      inputs += "program " + name + " " + hash_file(bin_dir_ / name) + "\n";
    for (const auto& r : p.runs)
      inputs += "run " + r.name + " after " + std::to_string(r.after.size()) + "\n" +
                scene_hash(scene_of(stage, r), schema_of(r.program), out_) + "\n";
    const std::string hash = hash_text(inputs);
    json record = store.reusable(hash);
    if (!record.is_null()) {
      say(stage + ": inputs unchanged (hash " + hash + "), reusing " + store.dir().string());
      record["reused"] = true;
    } else {
      say(stage + ": running " + std::to_string(p.runs.size()) + " run(s) (inputs hash " + hash +
          ")");
      record = execute(stage, p, hash);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f s", record["wall_time_s"].get<double>());
      say(stage + ": done in " + buf);
    }
    records_[stage] = record;
    chain_ += stage + ":" + hash + "\n";
  }

  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  json summary = io::summary_header("cermet-pipeline", wall, options_.threads);
  summary["inputs"] = params_.to_json();
  json stages = json::object();
  for (const auto& [stage, r] : records_.items())
    stages[stage] = {{"hash", r.value("hash", "")},
                     {"reused", r.value("reused", false)},
                     {"wall_time_s", r.value("wall_time_s", 0.0)},
                     {"dir", stage_dir(stage).string()}};
  summary["stages"] = stages;
  if (records_.contains("compare")) summary["checks"] = records_["compare"]["results"]["checks"];
  if (records_.contains("report"))
    summary["report"] = records_["report"]["results"].value("report_html", "");
  io::write_text_atomically(out_ / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace

json run_pipeline(const io::Parameters& params, const PipelineOptions& options) {
  Driver driver(params, options);
  return driver.run();
}

}  // namespace cermet::pipeline
