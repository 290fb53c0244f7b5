// cermet-study — parameter studies over a scene, each run in-process on the MCA solver:
//   sweep        the cartesian product of varied scene keys × structure seeds (the seed paper's
//                Fig. 6 study: interface.strength_ratio, narrow vs wide interfaces), one CSV row
//                per run, mean and spread over seeds per point, the Fig. 6 plots;
//   convergence  one scene at several automaton sizes and time-step safety factors: each run's
//                error against the finest and its wall time, and the cheapest setting within a
//                tolerance;
//   rate         one bending scene at several mandrel speeds × the other varied keys: each
//                metric's change from the slowest speed against the seed spread, the kinetic-to-
//                external-work ratio at the peak, the elastic load curve's linearity, and the
//                fastest speed that changes nothing beyond the spread.
// Under `mpirun -np N` the ranks share the list of runs (static round-robin) and rank 0 writes the
// tables; the runs are deterministic, so the tables equal the serial ones.
//
// 1. read the scene and the study options; expand the plan and validate every run's parameters
//    (a bad key or value ends here with exit 2, before anything is written);
// 2. reuse complete runs with the same resolved inputs, run the rest into OUT/runs/<index>_<tag>/;
// 3. gather the records on rank 0; write the tables, the plots and OUT/summary.json (last).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

#include "cermet/io/canvas.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/input_file.hpp"
#include "cermet/io/progress.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cli/cli.hpp"
#include "study/claims.hpp"
#include "study/compare_parts.hpp"
#include "study/convergence.hpp"
#include "study/execute.hpp"
#include "study/mpi_session.hpp"
#include "study/plan.hpp"
#include "study/plots.hpp"
#include "study/rate.hpp"
#include "study/table.hpp"

namespace {

using namespace cermet;
using nlohmann::json;
using study::Axis;
namespace fs = std::filesystem;
namespace po = boost::program_options;

constexpr const char* kProgram = "cermet-study";

std::vector<std::string> strings(const po::variables_map& vm, const char* name) {
  return vm.count(name) ? vm[name].as<std::vector<std::string>>() : std::vector<std::string>{};
}

/// Options that belong to the other command are an input error, not silently ignored.
void reject_options(const po::variables_map& vm, const std::string& command,
                    const std::vector<const char*>& names) {
  for (const char* n : names)
    if (vm.count(n) && !vm[n].defaulted())
      throw io::InputError(io::input_message("command line", std::string("--") + n,
                                             "not an option of '" + command + "'", "see --help"));
}

struct Context {
  study::MpiSession* mpi = nullptr;
  bool quiet = false;  ///< the user's --quiet (the other ranks get --quiet for the echo only)
};

study::ExecuteOptions execute_options(const cli::CommonOptions& opts, const po::variables_map& vm,
                                      const Context& ctx) {
  study::ExecuteOptions eo;
  eo.program = kProgram;
  eo.threads = opts.threads;
  eo.quiet = ctx.quiet;
  eo.write_snapshots = vm.count("no-snapshots") == 0;
  for (const auto& d : strings(vm, "reuse-from")) eo.reuse_from.emplace_back(d);
  if (vm.count("rerun-other-versions")) eo.required_version = io::version_string();
  return eo;
}

std::vector<std::string> axis_keys(const std::vector<Axis>& axes) {
  std::vector<std::string> k;
  for (const auto& a : axes) k.push_back(a.key);
  return k;
}

json axes_json(const std::vector<Axis>& axes) {
  json j = json::array();
  for (const auto& a : axes) j.push_back({{"key", a.key}, {"values", a.values}});
  return j;
}

/// The list of runs for summary.json: where, what, how it ended, how long it took.
json runs_json(const std::vector<Axis>& axes, const std::vector<json>& records) {
  json runs = json::array();
  for (const auto& r : records) {
    json values = json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) values[axes[a].key] = r["values"][a];
    json run = {{"index", r["index"]},
                {"run_dir", r["run_dir"]},
                {"values", values},
                {"seed", r["seed"]},
                {"status", r["status"]},
                {"reused", r["reused"]},
                {"wall_time_s", study::record_value(r, "wall_time_s")}};
    if (r.contains("error")) run["error"] = r["error"];
    if (r.contains("version")) run["version"] = r["version"];
    runs.push_back(run);
  }
  return runs;
}

json time_json(double wall_s, const std::vector<json>& records, int ranks) {
  double run_s = 0;
  int computed = 0, reused = 0;
  for (const auto& r : records) {
    if (r["reused"].get<bool>()) {
      ++reused;
      continue;
    }
    const json w = study::record_value(r, "wall_time_s");
    if (w.is_number()) run_s += w.get<double>(), ++computed;
  }
  return {{"wall_time_s", wall_s},
          {"ranks", ranks},
          {"runs_computed", computed},
          {"runs_reused", reused},
          {"computed_runs_wall_time_sum_s", run_s},
          {"mean_wall_time_per_computed_run_s", computed ? run_s / computed : 0.0}};
}

/// The head every study summary shares: program, version, wall time, the command, the status when
/// runs failed, the scene and its resolved inputs.
json study_summary(const std::string& command, double wall_s, int code,
                   const cli::CommonOptions& opts, const io::Parameters& base) {
  json summary = io::summary_header(kProgram, wall_s, opts.threads);
  summary["command"] = command;
  if (code != io::kExitOk) summary["status"] = "complete_with_failed_runs";
  summary["scene"] = fs::absolute(opts.scene).string();
  summary["overrides"] = opts.overrides;
  summary["inputs"] = base.to_json();
  return summary;
}

const std::vector<std::string> kSweepPlots = {"fig6a.png", "fig6a.svg", "fig6b.png", "fig6b.svg"};
const std::vector<std::string> kConvergencePlots = {"convergence.png", "convergence.svg"};

void remove_files(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& n : names) fs::remove(dir / n, ec);
}

/// Removes OUT/summary.json before the runs start: a study's summary must never describe a
/// study that is still running or ended early.
void retire_old_summary(const fs::path& out) {
  std::error_code ec;
  fs::remove(out / "summary.json", ec);
}

std::string plot_note(const cli::CommonOptions& opts, const io::Parameters& base,
                      std::size_t seeds) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s, d = %g um, %zu structure seed%s",
                opts.scene.filename().c_str(), base.real("mca.automaton_size_um"), seeds,
                seeds == 1 ? "" : "s");
  return buf;
}

/// "--sigma-t-MPa V" for the plot scripts: the binder's tensile strength that the normalised axes
/// divide by, stated on them. Nothing when a varied key changes the binder (the runs then do not
/// share one value).
std::vector<std::string> normalising_stress_args(const io::Parameters& base,
                                                 const std::vector<study::Axis>& axes) {
  for (const auto& a : axes)
    if (a.key.rfind("materials.", 0) == 0) return {};
  const double sigma_t_Pa = mixture::read_material_law(base).binder.tensile_strength_Pa();
  return {"--sigma-t-MPa", io::format_number(sigma_t_Pa * 1e-6, 6)};
}

/// `text` right-aligned in `width` columns, counting UTF-8 characters (the "±"), not bytes.
std::string right_aligned(const std::string& text, std::size_t width) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;
  return std::string(width > chars ? width - chars : 0, ' ') + text;
}

/// A metric at a point: "mean ± half-width of its 95 % interval (n)", or "mean (n=1)" where one
/// seed gives no interval (docs/theory/statistics.md §4).
std::string mean_cell(const json& s) {
  if (!s.contains("mean")) return "-";
  char b[64];
  if (s["ci95_half"].is_number())
    std::snprintf(b, sizeof b, "%.4g ± %.2g (%ld)", s["mean"].get<double>(),
                  s["ci95_half"].get<double>(), s["n"].get<long>());
  else
    std::snprintf(b, sizeof b, "%.4g (n=%ld)", s["mean"].get<double>(), s["n"].get<long>());
  return b;
}

void print_stats(const std::vector<Axis>& axes, const json& stats, const json& checks) {
  constexpr std::size_t kWidth = 24;
  std::printf(
      "%-34s %4s %s %s %s %s  %s\n", "point", "runs", right_aligned("strength", kWidth).c_str(),
      right_aligned("crit. angle, deg", kWidth).c_str(), right_aligned("energy", kWidth).c_str(),
      right_aligned("interface", kWidth).c_str(), "modes");
  for (const auto& row : stats) {
    std::string point;
    for (const auto& a : axes)
      point += (point.empty() ? "" : " ") + a.key.substr(a.key.rfind('.') + 1) + "=" +
               row["values"][a.key].get<std::string>();
    if (point.empty()) point = "(scene)";
    const auto cell = [&](const char* m) {
      return right_aligned(mean_cell(row["metrics"][m]), kWidth);
    };
    std::string modes;
    for (const auto& [mode, n] : row["fracture_modes"].items())
      modes += (modes.empty() ? "" : " ") + mode + ":" + std::to_string(n.get<int>());
    std::printf("%-34s %4ld %s %s %s %s  %s\n", point.c_str(), row["runs"].get<long>(),
                cell("strength_normalized").c_str(), cell("critical_angle_deg").c_str(),
                cell("fracture_energy_normalized_deg").c_str(), cell("interface_share").c_str(),
                modes.c_str());
  }
  std::printf(
      "(mean ± half-width of its 95 %% Student-t interval over the seeds (n); one seed: "
      "no interval)\n");
  for (const auto& c : checks) {
    std::string interval;
    if (c.contains("interval") && c["interval"].is_array())
      interval = " [" + c["interval"][0].dump() + ", " + c["interval"][1].dump() + "]";
    std::printf("check %-14s %s = %s%s (%s; paper: %s)\n", c["verdict"].get<std::string>().c_str(),
                c["check"].get<std::string>().c_str(), c["value"].dump().c_str(), interval.c_str(),
                c["criterion"].get<std::string>().c_str(), c["paper"].get<std::string>().c_str());
  }
  for (const auto& c : checks)
    if (c.contains("note"))
      std::printf("  note on '%s': %s\n", c["check"].get<std::string>().c_str(),
                  c["note"].get<std::string>().c_str());
}

/// Structure seeds: --seed-list, --seeds N (1..N), or the scene's own structure.seed.
std::vector<long> seeds_of(const po::variables_map& vm, const io::Parameters& base) {
  if (vm.count("seeds") && vm.count("seed-list"))
    throw io::InputError(
        io::input_message("command line", "--seeds", "given with --seed-list", "one of them"));
  std::vector<long> seeds;
  if (vm.count("seed-list")) {
    seeds = study::parse_seed_list("--seed-list", vm["seed-list"].as<std::string>());
  } else if (vm.count("seeds")) {
    const int n = vm["seeds"].as<int>();
    if (n < 1 || n > 10000)
      throw io::InputError(io::input_message(
          "command line", "--seeds", std::to_string(n) + " is out of range", "1 ... 10000"));
    for (long s = 1; s <= n; ++s) seeds.push_back(s);
  } else {
    seeds.push_back(base.integer("structure.seed"));
  }
  // Seeds change only a generated structure: with a map from a file or one phase every seed
  // would repeat the same run.
  const bool generated = base.text("mca.material") == "map" &&
                         (!base.has("mca.phase_map") || base.path("mca.phase_map").empty());
  if (seeds.size() > 1 && !generated)
    throw io::InputError(
        io::input_message(base.origin("mca.phase_map"), "mca.phase_map",
                          "several structure seeds, but the scene does not "
                          "generate its structure",
                          "one seed, or a scene with [structure] and no mca.phase_map"));
  return seeds;
}

int sweep(const cli::CommonOptions& opts, const io::Parameters& base, const po::variables_map& vm,
          const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  study::MpiSession& mpi = *ctx.mpi;
  reject_options(vm, "sweep",
                 {"sizes", "safety", "tolerance", "cost", "reference-summary", "speeds",
                  "spread-seeds", "no-elastic"});
  std::vector<Axis> axes;
  for (const auto& v : strings(vm, "vary"))
    axes.push_back(study::parse_axis("--vary", v, base.schema()));
  const std::vector<long> seeds = seeds_of(vm, base);
  const auto plan = study::make_plan(base.schema(), {opts.scene, opts.overrides, axes, seeds});

  if (mpi.rank() == 0) {
    retire_old_summary(opts.out);
    if (!ctx.quiet)
      std::fprintf(
          stderr,
          "%s: sweep of %zu runs (%zu points x %zu seeds) into %s on %d rank%s, %d thread%s each\n",
          kProgram, plan.size(), plan.size() / seeds.size(), seeds.size(), opts.out.c_str(),
          mpi.size(), mpi.size() == 1 ? "" : "s", opts.threads, opts.threads == 1 ? "" : "s");
  }
  const int ranks = mpi.size();
  const auto records = study::execute_plan(plan, opts.out, execute_options(opts, vm, ctx), mpi);
  mpi.finalize();  // rank 0 alone from here: tables, plot script (a fork), summary
  if (mpi.rank() != 0) return io::kExitOk;

  const json stats = study::point_statistics(axes, seeds.size(), records);
  const json checks = study::paper_checks(axes, records);
  io::StagedOutput out(opts.out);
  io::write_text_atomically(out.file("sweep.csv"), study::sweep_csv(axes, records));
  io::write_text_atomically(out.file("sweep_stats.csv"), study::stats_csv(axes, stats));
  study::PlotOutcome plots;
  if (vm.count("no-plots")) {
    plots.note = "--no-plots";
  } else if (axes.empty()) {
    plots.note = "nothing is varied but the seed: no curve to plot";
  } else {
    std::vector<std::string> args = {"--stats",   out.file("sweep_stats.csv").string(),
                                     "--x",       axes[0].key,
                                     "--out-dir", out.staging_dir().string(),
                                     "--note",    plot_note(opts, base, seeds.size())};
    for (std::size_t a = 1; a < axes.size(); ++a) args.insert(args.end(), {"--group", axes[a].key});
    for (auto& s : normalising_stress_args(base, axes)) args.push_back(std::move(s));
    plots = study::run_plot_script("plot_sweep.py", args);
  }
  if (!plots.made) remove_files(opts.out, kSweepPlots);  // old plots would not match the table
  if (!plots.made && !ctx.quiet && !vm.count("no-plots"))
    std::fprintf(stderr, "%s: plots skipped: %s; the CSV tables are written\n", kProgram,
                 plots.note.c_str());

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int code = study::exit_code_of(records);
  json summary = study_summary("sweep", wall, code, opts, base);
  summary["study"] = {
      {"axes", axes_json(axes)},
      {"structure_seeds", seeds},
      {"runs", plan.size()},
      {"threads_per_run", opts.threads},
      {"distribution", "static round-robin over MPI ranks (run i on rank i mod N)"},
      {"intervals",
       "ci95_*: the 95 % Student-t interval of the mean over a point's complete runs, null for "
       "fewer than two (docs/theory/statistics.md)"}};
  summary["time"] = time_json(wall, records, ranks);
  summary["runs"] = runs_json(axes, records);
  summary["table"] = stats;
  if (!checks.empty()) summary["paper_checks"] = checks;
  summary["plots"] = {{"made", plots.made},
                      {"files", plots.made ? json(kSweepPlots) : json::array()}};
  if (!plots.made) summary["plots"]["note"] = plots.note;
  summary["files"] = {"sweep.csv", "sweep_stats.csv", "runs/"};
  out.commit(summary);

  print_stats(axes, stats, checks);
  std::fflush(stdout);  // the table first, then the closing line on stderr
  if (!ctx.quiet)
    std::fprintf(stderr, "%s: wrote %s\n", kProgram, (opts.out / "summary.json").c_str());
  return code;
}

int convergence(const cli::CommonOptions& opts, const io::Parameters& base,
                const po::variables_map& vm, const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  study::MpiSession& mpi = *ctx.mpi;
  reject_options(vm, "convergence", {"seeds", "seed-list", "speeds", "spread-seeds", "no-elastic"});
  std::vector<Axis> axes;
  if (vm.count("sizes"))
    axes.push_back(study::parse_axis(
        "--sizes", "mca.automaton_size_um=" + vm["sizes"].as<std::string>(), base.schema()));
  if (vm.count("safety"))
    axes.push_back(study::parse_axis(
        "--safety", "mca.time_step_safety=" + vm["safety"].as<std::string>(), base.schema()));
  // Any other resolution key (FE refinements, once the FE runner plugs in) is one more axis.
  for (const auto& v : strings(vm, "vary"))
    axes.push_back(study::parse_axis("--vary", v, base.schema()));
  if (axes.empty())
    throw io::InputError(io::input_message("command line", "--sizes", "nothing to vary",
                                           "--sizes, --safety or --vary key=values"));
  const double tolerance = vm["tolerance"].as<double>();
  if (!(tolerance > 0 && tolerance < 10))
    throw io::InputError(io::input_message("command line", "--tolerance",
                                           std::to_string(tolerance) + " is out of range",
                                           "(0, 10), a relative error"));
  const std::string cost_name = vm["cost"].as<std::string>();
  if (cost_name != "wall" && cost_name != "steps")
    throw io::InputError(io::input_message("command line", "--cost", "'" + cost_name + "'",
                                           "wall (wall time) or steps (automaton-steps)"));
  const auto cost =
      cost_name == "wall" ? study::CostMeasure::WallTime : study::CostMeasure::AutomatonSteps;
  json reference = nullptr;
  if (vm.count("reference-summary")) {
    const std::string file = vm["reference-summary"].as<std::string>();
    json s;
    try {
      s = json::parse(io::read_input_text(file, "command line", "--reference-summary",
                                          "a summary.json", io::kMaxTextInputBytes));
    } catch (const json::exception&) {
    }
    if (!s.is_object() || !s.contains("results"))
      throw io::InputError(io::input_message(file, "--reference-summary",
                                             "no readable summary with results",
                                             "a summary.json of a complete run"));
    reference = study::summary_digest(s);
  }
  study::order_coarse_to_fine(axes);
  const std::vector<long> seeds = {base.integer("structure.seed")};
  const auto plan = study::make_plan(base.schema(), {opts.scene, opts.overrides, axes, seeds});

  if (mpi.rank() == 0) {
    retire_old_summary(opts.out);
    if (!ctx.quiet)
      std::fprintf(stderr,
                   "%s: convergence study of %zu runs into %s on %d rank%s; reference: %s\n",
                   kProgram, plan.size(), opts.out.c_str(), mpi.size(), mpi.size() == 1 ? "" : "s",
                   reference.is_null() ? ("the finest run, runs/" + plan.back().dir_name).c_str()
                                       : vm["reference-summary"].as<std::string>().c_str());
  }
  const int ranks = mpi.size();
  const auto records = study::execute_plan(plan, opts.out, execute_options(opts, vm, ctx), mpi);
  mpi.finalize();
  if (mpi.rank() != 0) return io::kExitOk;

  const json ev = study::evaluate_convergence(axes, records, reference, tolerance, cost);
  io::StagedOutput out(opts.out);
  io::write_text_atomically(out.file("convergence.csv"), study::convergence_csv(axes, ev));
  study::PlotOutcome plots;
  if (vm.count("no-plots")) {
    plots.note = "--no-plots";
  } else {
    std::string keys;
    for (const auto& k : axis_keys(axes)) keys += (keys.empty() ? "" : ",") + k;
    plots = study::run_plot_script(
        "plot_convergence.py",
        {"--csv", out.file("convergence.csv").string(), "--tolerance", std::to_string(tolerance),
         "--axes", keys, "--cost",
         cost == study::CostMeasure::WallTime ? "wall_time_s" : "automaton_steps", "--chosen",
         ev["chosen"].is_null() ? "-1" : std::to_string(ev["chosen"]["index"].get<long>()),
         "--out-dir", out.staging_dir().string()});
    if (!plots.made && !ctx.quiet)
      std::fprintf(stderr, "%s: plot skipped: %s; convergence.csv is written\n", kProgram,
                   plots.note.c_str());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int code = study::exit_code_of(records);
  json summary = study_summary("convergence", wall, code, opts, base);
  summary["study"] = {
      {"axes", axes_json(axes)}, {"runs", plan.size()}, {"threads_per_run", opts.threads}};
  summary["time"] = time_json(wall, records, ranks);
  summary["runs"] = runs_json(axes, records);
  summary["convergence"] = ev;
  summary["cheapest_within_tolerance"] =
      ev["chosen"].is_null() ? json(nullptr) : ev["chosen"]["settings"];
  summary["verdict"] = ev["verdict"];
  if (!plots.made) remove_files(opts.out, kConvergencePlots);
  summary["plots"] = {{"made", plots.made},
                      {"files", plots.made ? json(kConvergencePlots) : json::array()}};
  if (!plots.made) summary["plots"]["note"] = plots.note;
  summary["files"] = {"convergence.csv", "runs/"};
  out.commit(summary);

  std::printf("%s: %s\n", kProgram, ev["verdict"].get<std::string>().c_str());
  std::fflush(stdout);  // the table first, then the closing line on stderr
  if (!ctx.quiet)
    std::fprintf(stderr, "%s: wrote %s\n", kProgram, (opts.out / "summary.json").c_str());
  if (code == io::kExitOk && !ev["reference"]["complete"].get<bool>())
    return io::kExitNumericalError;
  return code;
}

const std::vector<std::string> kRatePlots = {"rate.png", "rate.svg"};

/// The speed axis, slowest first (the reference).
Axis speed_axis(const po::variables_map& vm, const io::Parameters& base) {
  if (!vm.count("speeds"))
    throw io::InputError(io::input_message("command line", "--speeds", "missing",
                                           "mandrel speeds in m/s, e.g. 0.4,1,2,4"));
  Axis a = study::parse_axis(
      "--speeds", "bending.velocity_m_per_s=" + vm["speeds"].as<std::string>(), base.schema());
  std::stable_sort(
      a.values.begin(), a.values.end(),
      [](const std::string& x, const std::string& y) { return std::stod(x) < std::stod(y); });
  if (a.values.size() < 2)
    throw io::InputError(io::input_message("command line", "--speeds", "one speed",
                                           "at least two speeds (the slowest is the reference)"));
  return a;
}

int rate(const cli::CommonOptions& opts, const io::Parameters& base, const po::variables_map& vm,
         const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  study::MpiSession& mpi = *ctx.mpi;
  reject_options(vm, "rate",
                 {"sizes", "safety", "cost", "reference-summary", "seeds", "seed-list"});
  if (base.text("scene.kind") != "bending")
    throw io::InputError(io::input_message(base.origin("scene.kind"), "scene.kind",
                                           "'" + base.text("scene.kind") + "'",
                                           "bending (the rate study varies the mandrel speed)"));
  std::vector<Axis> axes = {speed_axis(vm, base)};
  for (const auto& v : strings(vm, "vary")) {
    axes.push_back(study::parse_axis("--vary", v, base.schema()));
    if (axes.back().key == axes[0].key)
      throw io::InputError(io::input_message("command line", "--vary", axes.back().key,
                                             "another key: --speeds sets the speeds"));
  }
  const int extra = vm["spread-seeds"].as<int>();
  if (extra < 0 || extra > 100)
    throw io::InputError(io::input_message(
        "command line", "--spread-seeds", std::to_string(extra) + " is out of range", "0 ... 100"));
  const double tolerance = vm["tolerance"].as<double>();
  if (!(tolerance > 0 && tolerance < 10))
    throw io::InputError(io::input_message("command line", "--tolerance",
                                           std::to_string(tolerance) + " is out of range",
                                           "(0, 10), a relative change"));
  const long seed0 = base.integer("structure.seed");
  const auto plan = study::make_plan(base.schema(), {opts.scene, opts.overrides, axes, {seed0}});
  // The seed spread at the fastest speed: extra structure seeds after the scene's own.
  std::vector<study::PlannedRun> spread_plan;
  if (extra > 0) {
    std::vector<Axis> spread_axes = axes;
    spread_axes[0].values = {axes[0].values.back()};
    std::vector<long> seeds;
    for (long s = 1; long(seeds.size()) < extra; ++s)
      if (s != seed0) seeds.push_back(s);
    spread_plan = study::make_plan(base.schema(), {opts.scene, opts.overrides, spread_axes, seeds});
  }
  // The elastic load curve at each speed (and start mode, when varied): plasticity and fracture
  // off, to 1 degree — what is left of its non-linearity is inertia.
  std::vector<Axis> elastic_axes = {axes[0]};
  for (const auto& a : axes)
    if (a.key == "bending.start") elastic_axes.push_back(a);
  std::vector<std::string> elastic_overrides = opts.overrides;
  for (const char* o :
       {"effects.plasticity=false", "effects.fracture=false", "bending.max_angle_deg=1.05"})
    elastic_overrides.emplace_back(o);
  std::vector<study::PlannedRun> elastic_plan;
  if (!vm.count("no-elastic"))
    elastic_plan =
        study::make_plan(base.schema(), {opts.scene, elastic_overrides, elastic_axes, {seed0}});

  if (mpi.rank() == 0) {
    retire_old_summary(opts.out);
    if (!ctx.quiet)
      std::fprintf(stderr,
                   "%s: rate study of %zu + %zu spread + %zu elastic runs into %s on %d rank%s\n",
                   kProgram, plan.size(), spread_plan.size(), elastic_plan.size(), opts.out.c_str(),
                   mpi.size(), mpi.size() == 1 ? "" : "s");
  }
  const int ranks = mpi.size();
  const auto eo = execute_options(opts, vm, ctx);
  const auto records = study::execute_plan(plan, opts.out, eo, mpi);
  const auto spread_records = study::execute_plan(spread_plan, opts.out / "spread", eo, mpi);
  const auto elastic_records = study::execute_plan(elastic_plan, opts.out / "elastic", eo, mpi);
  mpi.finalize();
  if (mpi.rank() != 0) return io::kExitOk;

  const json ev =
      study::evaluate_rate(axes, records, spread_records, std::size_t(extra), tolerance);
  json elastic = json::array();
  for (const auto& r : elastic_records) {
    json row = {{"run_dir", "elastic/" + r["run_dir"].get<std::string>()}, {"status", r["status"]}};
    for (std::size_t a = 0; a < elastic_axes.size(); ++a) row[elastic_axes[a].key] = r["values"][a];
    for (const char* d :
         {"load_linearity_r2", "load_linearity_max_deviation", "kinetic_to_external_work_at_peak"})
      row[d] = study::diagnostic_value(r, d);
    elastic.push_back(row);
  }
  io::StagedOutput out(opts.out);
  io::write_text_atomically(out.file("rate.csv"), study::rate_csv(axes, ev));
  {
    std::string csv;
    for (const auto& a : elastic_axes) csv += a.key + ",";
    csv += "load_linearity_r2,load_linearity_max_deviation,status,run_dir\n";
    for (const auto& row : elastic) {
      for (const auto& a : elastic_axes) csv += study::csv_cell(row[a.key]) + ",";
      csv += study::csv_cell(row["load_linearity_r2"]) + "," +
             study::csv_cell(row["load_linearity_max_deviation"]) + "," +
             study::csv_cell(row["status"]) + "," + study::csv_cell(row["run_dir"]) + "\n";
    }
    io::write_text_atomically(out.file("elastic_linearity.csv"), csv);
  }
  study::PlotOutcome plots;
  if (vm.count("no-plots")) {
    plots.note = "--no-plots";
  } else {
    std::vector<std::string> args = {"--rate",    out.file("rate.csv").string(),
                                     "--elastic", out.file("elastic_linearity.csv").string(),
                                     "--out-dir", out.staging_dir().string(),
                                     "--note",    plot_note(opts, base, std::size_t(extra) + 1)};
    for (std::size_t a = 1; a < axes.size(); ++a) args.insert(args.end(), {"--group", axes[a].key});
    for (auto& s : normalising_stress_args(base, axes)) args.push_back(std::move(s));
    plots = study::run_plot_script("plot_rate.py", args);
  }
  if (!plots.made) remove_files(opts.out, kRatePlots);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<json> all = records;
  all.insert(all.end(), spread_records.begin(), spread_records.end());
  all.insert(all.end(), elastic_records.begin(), elastic_records.end());
  const int code = study::exit_code_of(all);
  json summary = study_summary("rate", wall, code, opts, base);
  summary["study"] = {
      {"axes", axes_json(axes)},
      {"spread_seeds_at_fastest_speed", extra},
      {"runs", plan.size()},
      {"spread_runs", spread_plan.size()},
      {"elastic_runs", elastic_plan.size()},
      {"elastic_overrides",
       {"effects.plasticity=false", "effects.fracture=false", "bending.max_angle_deg=1.05"}}};
  summary["time"] = time_json(wall, all, ranks);
  summary["runs"] = runs_json(axes, records);
  summary["rate"] = ev;
  summary["elastic_linearity"] = elastic;
  summary["chosen_speed_m_per_s"] = ev["chosen_speed_m_per_s"];
  summary["verdict"] = ev["verdict"];
  summary["plots"] = {{"made", plots.made},
                      {"files", plots.made ? json(kRatePlots) : json::array()}};
  if (!plots.made) summary["plots"]["note"] = plots.note;
  summary["files"] = {"rate.csv", "elastic_linearity.csv", "runs/", "spread/runs/",
                      "elastic/runs/"};
  out.commit(summary);
  std::printf("%s: %s\n", kProgram, ev["verdict"].get<std::string>().c_str());
  for (const auto& s : ev["speeds"])
    std::printf("  %6g m/s: %s, largest relative change %s\n", s["speed_m_per_s"].get<double>(),
                s["acceptable"].get<bool>() ? "acceptable" : "changes a metric beyond the spread",
                s["largest_relative_change"].dump().c_str());
  std::fflush(stdout);
  if (!ctx.quiet)
    std::fprintf(stderr, "%s: wrote %s\n", kProgram, (opts.out / "summary.json").c_str());
  return code;
}

/// --part NAME=DIR: a part's sweep folder, read from its sweep.csv. With `claim_names` NAME must
/// be one of the paper study's parts; otherwise any name.
study::Parts parts_of(const po::variables_map& vm, bool claim_names = true) {
  study::Parts parts;
  std::string names;
  for (const auto& n : study::claim_part_names()) names += (names.empty() ? "" : ", ") + n;
  const std::string accepted =
      claim_names ? "NAME=DIR, NAME one of " + names + ", DIR a sweep folder with sweep.csv"
                  : "NAME=DIR, DIR a sweep folder with sweep.csv";
  const auto bad = [&](const std::string& v, const std::string& what) {
    return io::InputError(
        io::input_message("command line", "--part", "'" + v + "': " + what, accepted));
  };
  const auto given = strings(vm, "part");
  if (given.empty()) throw bad("", "no part given");
  for (const auto& v : given) {
    const auto eq = v.find('=');
    if (eq == std::string::npos) throw bad(v, "no '='");
    const std::string name = v.substr(0, eq);
    const fs::path dir = v.substr(eq + 1);
    const auto& known = study::claim_part_names();
    if (claim_names && std::find(known.begin(), known.end(), name) == known.end())
      throw bad(v, "unknown part name");
    if (name.empty()) throw bad(v, "empty part name");
    if (parts.count(name)) throw bad(v, "part given twice");
    if (!fs::is_directory(dir)) throw bad(v, "no such folder");
    if (!fs::is_regular_file(dir / "sweep.csv")) throw bad(v, "no sweep.csv in the folder");
    parts.emplace(name, study::RunTable::read(dir / "sweep.csv"));
  }
  return parts;
}

/// Options that only the commands which run the solver take; claims and compare read finished
/// sweeps and reject them.
const std::vector<const char*> kRunOptions = {"vary",  "seeds",  "seed-list",         "reuse-from",
                                              "sizes", "safety", "reference-summary", "speeds",
                                              "scene", "set"};

/// The two files of a report command (STEM.json, STEM.md) and the summary's head, with the wall
/// time since `start` and "command" = STEM (the caller renames it where they differ).
json write_report(io::StagedOutput& out, const std::string& stem, const json& doc,
                  const std::string& markdown, std::chrono::steady_clock::time_point start) {
  io::write_text_atomically(out.file(stem + ".json"), doc.dump(2) + "\n");
  io::write_text_atomically(out.file(stem + ".md"), markdown);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json summary = io::summary_header(kProgram, wall, 1);
  summary["command"] = stem;
  return summary;
}

/// claims: the paper's claims checked one by one on the study's parts (study/claims.hpp).
int claims(const cli::CommonOptions& opts, const po::variables_map& vm, const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  reject_options(vm, "claims", kRunOptions);
  const study::Parts parts = parts_of(vm);
  ctx.mpi->finalize();
  if (ctx.mpi->rank() != 0) return io::kExitOk;
  const json doc = study::evaluate_claims(parts);
  io::StagedOutput out(opts.out);
  json summary = write_report(out, "claims", doc, study::claims_markdown(doc), start);
  summary["parts"] = doc["parts"];
  summary["missing_parts"] = doc["missing_parts"];
  json verdicts = json::object();
  for (const auto& c : doc["claims"]) verdicts[c["id"].get<std::string>()] = c["verdict"];
  summary["verdicts"] = verdicts;
  summary["files"] = {"claims.md", "claims.json"};
  out.commit(summary);
  for (const auto& c : doc["claims"])
    std::printf("%-3s %-21s %s  (%s)\n", c["id"].get<std::string>().c_str(),
                c["verdict"].get<std::string>().c_str(), c["ours"].get<std::string>().c_str(),
                c["criterion"]["text"].get<std::string>().c_str());
  std::fflush(stdout);
  if (!ctx.quiet)
    std::fprintf(stderr, "%s: wrote %s\n", kProgram, (opts.out / "claims.md").c_str());
  return io::kExitOk;  // claims not reproduced are results, not errors
}

/// compare: two sweeps of the same points, the second against the first (study/compare_parts.hpp).
int compare(const cli::CommonOptions& opts, const po::variables_map& vm, const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  reject_options(vm, "compare", kRunOptions);
  const auto given = strings(vm, "part");
  if (given.size() != 2)
    throw io::InputError(io::input_message("command line", "--part",
                                           std::to_string(given.size()) + " given",
                                           "exactly two: the reference, then the changed sweep"));
  const study::Parts parts = parts_of(vm, false);
  const auto name = [](const std::string& v) { return v.substr(0, v.find('=')); };
  const std::string key = vm["key"].as<std::string>();
  for (const auto& [part, table] : parts)
    if (!table.has(key))
      throw io::InputError(io::input_message(table.origin(), "--key", "no column '" + key + "'",
                                             "a varied key of both"));
  ctx.mpi->finalize();
  if (ctx.mpi->rank() != 0) return io::kExitOk;
  const json doc = study::compare_parts(parts, name(given[0]), name(given[1]), key,
                                        study::default_comparison_metrics());
  io::StagedOutput out(opts.out);
  json summary = write_report(out, "comparison", doc, study::comparison_markdown(doc), start);
  summary["command"] = "compare";
  summary["comparison"] = doc;
  summary["files"] = {"comparison.md", "comparison.json"};
  out.commit(summary);
  if (!ctx.quiet)
    std::fprintf(stderr, "%s: wrote %s\n", kProgram, (opts.out / "comparison.md").c_str());
  return io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  study::MpiSession mpi(argc, argv);
  Context ctx;
  ctx.mpi = &mpi;
  std::vector<char*> args(argv, argv + argc);
  for (char* a : args) ctx.quiet |= std::strcmp(a, "--quiet") == 0 || std::strcmp(a, "-q") == 0;
  // The resolved scene is echoed once, by rank 0; the others still report their runs.
  static char quiet_flag[] = "--quiet";
  if (mpi.rank() != 0 && !ctx.quiet) args.push_back(quiet_flag);
  args.push_back(nullptr);

  cli::Program program;
  program.name = kProgram;
  program.description =
      "Parameter studies over a scene on the MCA solver. 'sweep': every combination of the --vary "
      "values times the structure seeds, one run each (reused when complete with the same inputs), "
      "into OUT/runs/; sweep.csv (one row per run), sweep_stats.csv (mean, std, min, max and the "
      "95 % Student-t interval of the mean over seeds), fig6a/fig6b plots (PNG, SVG; mean and 95 % "
      "interval) and summary.json. 'convergence': the scene at several "
      "automaton sizes and time-step safety factors, each run's relative error against the finest "
      "in strength, critical angle and fracture energy, its wall time, and the cheapest setting "
      "within --tolerance; convergence.csv, convergence.png/.svg, summary.json. 'rate': a bending "
      "scene at several --speeds times the --vary keys; each metric's change from the slowest "
      "speed against the seed spread at the fastest (--spread-seeds), the kinetic-to-external-work "
      "ratio at the peak, the elastic load curve's linearity over 0.1-1 deg, and the fastest "
      "acceptable speed; rate.csv, elastic_linearity.csv, rate.png/.svg, summary.json. Under "
      "mpirun the ranks share the runs and rank 0 writes the tables. 'claims': the seed paper's "
      "claims "
      "checked one by one on the paper study's parts (--part NAME=DIR, each a sweep folder), each "
      "quantity with its 95 % interval against a range fixed for the paper's words, verdict "
      "reproduced / not reproduced / not resolved; claims.md, claims.json, summary.json (no scene; "
      "exit 0 whatever the verdicts). 'compare': two sweeps of the same points (--part A=DIR "
      "--part B=DIR, the reference first; points paired by --key), each metric's means with 95 % "
      "intervals and the ratio B/A with its log-delta 95 % interval, a change resolved only when "
      "that interval excludes 1; comparison.md, comparison.json, summary.json (no scene).";
  program.sample_runs =
      "  cermet-study sweep --scene data/scenes/study_interface_strength.ini \\\n"
      "      --vary interface.strength_ratio=0.5,0.7,1.0,1.3,1.6,2.0,2.5 --seeds 3 --out out/fig6\n"
      "  cermet-study sweep --scene data/scenes/study_wide_vs_narrow.ini --vary "
      "interface.kind=narrow,wide \\\n"
      "      --out out/wide --reuse-from out/fig6\n"
      "  mpirun -np 2 cermet-study sweep --scene data/scenes/study_tiny.ini \\\n"
      "      --vary interface.strength_ratio=0.5,2.5 --out out/tiny\n"
      "  cermet-study convergence --scene data/scenes/three_point_bending.ini --sizes 1.0,0.8,0.6 "
      "\\\n"
      "      --safety 0.25,0.15 --tolerance 0.05 --out out/convergence\n"
      "  cermet-study rate --scene data/scenes/three_point_bending.ini --speeds 0.4,1,2,4 \\\n"
      "      --vary bending.start=quasi_static,rest --vary interface.strength_ratio=0.7,1.0,2.5 "
      "--out out/rate\n"
      "  cermet-study claims --part fig6=out/paper-study/screening/fig6 \\\n"
      "      --part fig8=out/paper-study/screening/fig8 --out out/claims\n";
  program.declare = mca::declare_scene_parameters;
  program.positional = "command";
  // 'claims' and 'compare' read the parts' tables, not a scene.
  program.needs_scene = true;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "claims") == 0 || std::strcmp(argv[i], "compare") == 0)
      program.needs_scene = false, program.echo = false;
  program.extra_options = [](po::options_description& d) {
    d.add_options()("command", po::value<std::string>(),
                    "sweep | convergence | rate | claims | compare (positional)")(
        "vary", po::value<std::vector<std::string>>()->composing(),
        "a varied scene key: --vary section.key=v1,v2,... (repeatable; the product is run)")(
        "seeds", po::value<int>(),
        "sweep: structure seeds 1..N (default: the scene's structure.seed)")(
        "seed-list", po::value<std::string>(), "sweep: structure seeds, e.g. 3,7,11")(
        "reuse-from", po::value<std::vector<std::string>>()->composing(),
        "another study folder whose complete runs with the same inputs are copied in (repeatable)")(
        "rerun-other-versions",
        "reuse only runs made by this version of cermet (default: any run with the same inputs)")(
        "no-snapshots", "no HDF5 snapshots in the run folders")("no-plots", "tables only")(
        "sizes", po::value<std::string>(),
        "convergence: automaton sizes d in um, e.g. 1.0,0.8,0.6")(
        "safety", po::value<std::string>(),
        "convergence: time-step safety factors, e.g. 0.25,0.15")(
        "tolerance", po::value<double>()->default_value(0.05, "0.05"),
        "convergence: largest relative error accepted in every metric")(
        "cost", po::value<std::string>()->default_value("wall"),
        "convergence: what 'cheapest' means: wall (wall time) or steps (automaton-steps)")(
        "reference-summary", po::value<std::string>(),
        "convergence: compare against this run's summary.json instead of the finest run")(
        "speeds", po::value<std::string>(),
        "rate: mandrel speeds in m/s, e.g. 0.4,1,2,4 (the slowest is the reference)")(
        "spread-seeds", po::value<int>()->default_value(2),
        "rate: extra structure seeds run at the fastest speed for the seed spread")(
        "no-elastic", "rate: skip the elastic load-linearity runs")(
        "part", po::value<std::vector<std::string>>()->composing(),
        "claims: a part of the paper study, NAME=DIR (DIR a sweep folder with sweep.csv; "
        "repeatable; NAME fig6, wide_linear, wide_power, modified, fig8, fig8_resolution or "
        "resolution; compare: exactly two, any names, the reference first)")(
        "key", po::value<std::string>()->default_value("interface.strength_ratio"),
        "compare: the varied key whose values pair the two sweeps' points");
  };
  program.body = [&ctx](const cli::CommonOptions& opts, const io::Parameters& p,
                        const po::variables_map& vm) {
    try {
      const std::string command = vm.count("command") ? vm["command"].as<std::string>() : "";
      if (command == "sweep") return sweep(opts, p, vm, ctx);
      if (command == "convergence") return convergence(opts, p, vm, ctx);
      if (command == "rate") return rate(opts, p, vm, ctx);
      if (command == "claims") return claims(opts, vm, ctx);
      if (command == "compare") return compare(opts, vm, ctx);
      throw io::InputError(io::input_message("command line", "command",
                                             command.empty() ? "missing" : "'" + command + "'",
                                             "sweep, convergence, rate, claims or compare"));
    } catch (const io::InputError&) {
      // Every rank fails alike on bad input; rank 0 alone says so.
      if (ctx.mpi->rank() != 0) return io::kExitInputError;
      throw;
    } catch (const mca::RunInterrupted& e) {
      // A signal stopped the run in progress after its checkpoint: the same command again reuses
      // the complete runs and resumes this one.
      std::fprintf(stderr, "cermet-study: %s; rerun the same command to resume\n", e.what());
      return mca::kExitCheckpointed;
    }
  };
  return cli::run_program(program, int(args.size()) - 1, args.data());
}
