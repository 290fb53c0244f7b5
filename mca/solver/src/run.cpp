#include "cermet/mca/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/io/progress.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/lattice_report.hpp"
#include "cermet/mca/snapshot_writer.hpp"
#include "cermet/mca/stability.hpp"
#include "cermet/mca/state_stream.hpp"
#include "cermet/mixture/pair_strength.hpp"

namespace cermet::mca {

namespace {

void write_breaks_csv(const Solver& s, const std::filesystem::path& file) {
  std::ofstream out(file);
  out << "time_us,pair,i,j,pair_type,cause,x_um,y_um,sigma_MPa,tau_MPa\n";
  char buf[256];
  for (const auto& e : s.breaks()) {
    std::snprintf(buf, sizeof buf, "%.6f,%u,%u,%u,%s,%s,%.4f,%.4f,%.3f,%.3f\n", e.time_s * 1e6,
                  e.pair, e.i, e.j, mixture::to_string(mixture::PairType(e.type)),
                  e.cause == BreakCause::DruckerPrager ? "drucker_prager" : "ultimate_strain",
                  e.x_m * 1e6, e.y_m * 1e6, e.sigma_Pa / 1e6, e.tau_Pa / 1e6);
    out << buf;
  }
  io::check_written(out, file);
}

nlohmann::json ledger_json(const EnergyLedger& e) {
  return {{"kinetic_J_per_m", e.kinetic},
          {"elastic_J_per_m", e.elastic},
          {"plastic_J_per_m", e.plastic},
          {"fracture_J_per_m", e.fracture},
          {"damping_J_per_m", e.damping},
          {"friction_J_per_m", e.friction},
          {"external_work_J_per_m", e.external_work},
          {"initial_J_per_m", e.initial},
          {"balance_residual_J_per_m", e.balance_residual()}};
}

}  // namespace

nlohmann::json run_simulation(Model& model, Scenario& scenario, const RunConfig& config,
                              const io::StagedOutput& out, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  SolverSettings settings = config.solver;
  settings.threads = opt.threads;
  settings.min_chunk_automata = opt.sweep_chunk_automata;
  scenario.setup(model, settings);
  // After the setup (which may set the initial motion), before the solver (which takes dt and
  // the initial energy from the masses): docs/theory/mass-scaling.md.
  const MassScalingReport mass_scaling = apply_mass_scaling(model, config.mass_scaling);
  // With the masses the solver will use: an input error before anything runs or is written.
  check_time_step_safety(model, settings.time_step_safety, config.time_step_safety_origin);
  Solver solver(model, settings);
  scenario.start(solver);

  const double dt = solver.time_step_s();
  const double expected =
      config.end_time_s > 0 ? config.end_time_s : scenario.expected_duration_s(solver);
  const long expected_steps = std::max(1L, long(std::ceil(expected / dt)));
  const long row_interval = std::max(1L, expected_steps / std::max(1, config.series_points));
  const long chunk = std::min<long>(row_interval, config.energy_check_interval);
  const long snapshot_interval =
      config.snapshot_count > 0 ? std::max(1L, expected_steps / config.snapshot_count) : 0;
  // Without an explicit end time the scenario stops itself; 3x its estimate is a safety net.
  const double time_limit = config.end_time_s > 0 ? config.end_time_s : 3.0 * expected;

  // Checkpoints (checkpoint.hpp): the run driver's position is saved with the solver's and the
  // scenario's state; a restart loads it all over this freshly built run.
  const CheckpointSettings& cp = config.checkpoint;
  const std::filesystem::path checkpoint = checkpoint_file(cp, out.out_dir());
  std::filesystem::path restart = opt.restart_file;
  if (restart.empty() && opt.resume && std::filesystem::exists(checkpoint)) restart = checkpoint;
  const CheckpointIdentity identity{config.scene_text, opt.write_snapshots};
  long steps_into_chunk = 0, last_row = 0, last_snapshot = 0;

  std::unique_ptr<SnapshotWriter> snaps;
  const auto driver_state = [&](StateStream& st) {
    st.io(steps_into_chunk);
    st.io(last_row);
    st.io(last_snapshot);
    if (snaps) st.io(*snaps);
  };
  const std::filesystem::path series_file = out.file("series.csv");
  if (!restart.empty()) {
    StateStream driver = read_checkpoint(restart, identity, solver, scenario, out);
    // The checkpoint's copy of the snapshot file is read back into a new one, call by call.
    const std::filesystem::path earlier = out.file(".snapshots.checkpoint.h5");
    if (opt.write_snapshots) {
      std::filesystem::rename(out.file("snapshots.h5"), earlier);
      snaps = std::make_unique<SnapshotWriter>(out.file("snapshots.h5"));
    }
    driver_state(driver);
    if (!driver.at_end())
      throw CheckpointRefused(
          io::input_message(restart.string(), "--restart", "damaged: driver state"));
    if (snaps) {
      snaps->copy_earlier(earlier);
      std::filesystem::remove(earlier);
    }
    if (!opt.quiet)
      std::fprintf(stderr, "cermet-mca: continuing from %s at step %ld (t = %.6g us)\n",
                   restart.c_str(), solver.step_count(), solver.time_s() * 1e6);
  } else if (opt.write_snapshots) {
    snaps = std::make_unique<SnapshotWriter>(out.file("snapshots.h5"));
    snaps->write(solver, "initial", scenario.snapshot_clock(solver, "initial"));
  }
  std::ofstream series(series_file, restart.empty() ? std::ios::trunc : std::ios::app);
  if (restart.empty()) {
    series << "time_us,step,kinetic_J_per_m,elastic_J_per_m,plastic_J_per_m,fracture_J_per_m,"
              "damping_J_per_m,friction_J_per_m,external_work_J_per_m,balance_residual_J_per_m,"
              "broken_binder,"
              "broken_tic,broken_interface,broken_transition";
    for (const auto& c : scenario.columns()) series << "," << c;
    series << "\n";
  }
  const auto write_row = [&](const std::vector<double>& scene_values) {
    const EnergyLedger& e = solver.energy();
    const auto b = solver.broken_by_type();
    char buf[512];
    std::snprintf(
        buf, sizeof buf, "%.9g,%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%ld,%ld,%ld,%ld",
        solver.time_s() * 1e6, solver.step_count(), e.kinetic, e.elastic, e.plastic, e.fracture,
        e.damping, e.friction, e.external_work, e.balance_residual(), b[0], b[1], b[2], b[3]);
    series << buf;
    for (double v : scene_values) {
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      series << buf;
    }
    series << "\n";
    // A full disk shows as a failed stream as soon as a buffer cannot be written: stop then, not
    // after the whole run.
    if (!series) throw io::OutputError(io::output_message(series_file, "the file"));
  };
  if (restart.empty()) write_row(scenario.observe(solver));

  // After every step: a checkpoint when one is due; after a signal or at checkpoint.stop_at_step
  // the run stops there (RunInterrupted).
  StopSignals signals;
  auto last_checkpoint = std::chrono::steady_clock::now();
  const auto checkpoint_boundary = [&] {
    const long step = solver.step_count();
    const int signal = StopSignals::pending();
    const bool stop = signal != 0 || (cp.stop_at_step > 0 && step == cp.stop_at_step);
    const bool due =
        stop || (cp.every_steps > 0 && step % cp.every_steps == 0) ||
        (cp.every_minutes > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint)
                 .count() >= 60.0 * cp.every_minutes);
    if (!due) return;
    series.flush();
    io::check_written(series, series_file);
    StateStream driver;
    driver_state(driver);
    const CheckpointWriteReport r =
        write_checkpoint(checkpoint, identity, solver, scenario, driver, out);
    last_checkpoint = std::chrono::steady_clock::now();
    if (!opt.quiet)
      std::fprintf(
          stderr, "cermet-mca: checkpoint at step %ld (t = %.6g us): %s, %.1f MB in %.2f s\n", step,
          solver.time_s() * 1e6, checkpoint.c_str(), double(r.bytes) / 1e6, r.seconds);
    if (stop)
      throw RunInterrupted(checkpoint, step,
                           signal == SIGTERM  ? "stopped by SIGTERM"
                           : signal == SIGINT ? "stopped by SIGINT"
                                              : "stopped at checkpoint.stop_at_step");
  };

  io::Progress progress("cermet-mca " + scenario.name(), opt.quiet);
  std::string stop_reason = "scenario finished";
  // Time outside the solver's step: energy checks, observation, series rows, snapshots, progress
  // and the final files (the "output" phase of the timing report).
  double output_s = 0;
  auto output_start = std::chrono::steady_clock::now();
  const auto output_since = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - output_start).count();
  };
  while (true) {
    // A chunk of steps between observations, step by step for the checkpoints (a restart comes
    // back into the chunk where the checkpoint left it).
    for (; steps_into_chunk < chunk; checkpoint_boundary()) {
      solver.step();
      ++steps_into_chunk;
    }
    steps_into_chunk = 0;
    output_start = std::chrono::steady_clock::now();
    solver.update_energy();  // NaN / blow-up → io::NumericalError
    std::vector<double> values = scenario.observe(solver);
    const bool done = scenario.finished(solver);
    const long step = solver.step_count();
    if (step - last_row >= row_interval || done) {
      write_row(values);
      last_row = step;
    }
    std::string label;
    if (snaps && (scenario.snapshot_due(solver, label) ||
                  (snapshot_interval > 0 && step - last_snapshot >= snapshot_interval))) {
      const std::string name =
          label.empty() ? "t_" + std::to_string(solver.time_s() * 1e6) + "_us" : label;
      snaps->write(solver, name, scenario.snapshot_clock(solver, name));
      scenario.on_snapshot(solver, name, out);
      last_snapshot = step;
    }
    char detail[320];
    std::snprintf(detail, sizeof detail, "t = %.4g us, %s", solver.time_s() * 1e6,
                  scenario.status(solver).c_str());
    progress.update(scenario.progress(solver), detail);
    output_s += output_since();
    if (done) break;
    if (solver.time_s() >= time_limit) {
      stop_reason = config.end_time_s > 0 ? "mca.end_time_us reached"
                                          : "time limit (3x the expected duration)";
      break;
    }
    if (config.max_steps > 0 && step >= config.max_steps) {
      stop_reason = "mca.max_steps reached";
      break;
    }
  }
  output_start = std::chrono::steady_clock::now();
  progress.finish(scenario.status(solver));
  if (snaps) {
    snaps->write(solver, "final", scenario.snapshot_clock(solver, "final"));
    scenario.on_snapshot(solver, "final", out);
    snaps->finish(out.file("snapshots.xdmf"));
  }
  io::check_written(series, series_file);
  series.close();
  write_breaks_csv(solver, out.file("breaks.csv"));
  scenario.write_outputs(solver, out);
  const std::vector<std::string> warnings = scenario.warnings(solver);
  for (const auto& w : warnings) std::fprintf(stderr, "cermet-mca: warning: %s\n", w.c_str());
  output_s += output_since();
  if (!opt.quiet)
    std::fprintf(stderr,
                 "%s  %-12s %9.3f s  (outside the step: energy checks, series, snapshots)\n",
                 solver.timing_report().c_str(), "output", output_s);

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  double loop_s = 0;
  nlohmann::json phases;
  const auto ph = solver.stage_seconds();
  for (int k = 0; k < int(StepStage::Count); ++k) {
    loop_s += ph[std::size_t(k)];
    phases[to_string(StepStage(k))] = ph[std::size_t(k)];
  }
  return {
      {"scene", scenario.name()},
      {"stop_reason", stop_reason},
      {"results", scenario.results(solver)},
      {"energy", ledger_json(solver.energy())},
      {"model",
       {{"automata", model.automaton_count()},
        {"pairs", model.pairs.size()},
        {"materials", model.materials.size()},
        {"rows", model.lattice.rows},
        {"columns", model.lattice.columns},
        {"plane", scene::to_string(model.plane)},
        {"bytes_per_automaton", double(model.memory_bytes()) / double(model.automaton_count())}}},
      {"lattice", lattice_report(model)},
      {"time_step_s", dt},
      {"steps", solver.step_count()},
      {"simulated_time_us", solver.time_s() * 1e6},
      {"snapshots", snaps ? snaps->count() : 0},
      {"warnings", warnings},
      {"performance",
       {{"wall_time_s", wall},
        {"loop_time_s", loop_s},
        {"automaton_steps_per_s",
         loop_s > 0 ? double(solver.step_count()) * double(model.automaton_count()) / loop_s : 0.0},
        {"phase_seconds", phases},
        {"mass_scaling", mass_scaling.to_json()},
        {"output_s", output_s}}}};
}

}  // namespace cermet::mca
