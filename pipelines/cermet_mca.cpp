// cermet-mca — movable-cellular-automaton simulation of a cermet specimen: three-point bending
// (the seed paper's test), uniaxial tension/compression, or the patch test.
//
// 1. read the scene: specimen, materials and mixing laws, MCA and scenario keys;
// 2. take the phase map from mca.phase_map, or generate it from [structure], or fill the
//    specimen with one phase (mca.material = binder | ceramic);
// 3. place automata, link them, give bonds their strengths;
// 4. run the scenario; write series.csv, breaks.csv, snapshots.h5/.xdmf, summary.json.
// Checkpoints (checkpoint.* keys, and on SIGTERM/SIGINT: exit 75) and --restart FILE continue a
// run bitwise (docs/user-guide.md, "Checkpoint and restart").
// --bench instead measures automaton-steps per second (elastic only and full physics).
#include <cstdio>
#include <iostream>

#include "cermet/io/errors.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/parameters.hpp"
#include "cermet/mca/run_scene.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cli/cli.hpp"

namespace {

using namespace cermet;
namespace po = boost::program_options;

int bench(const cli::CommonOptions& opts, const io::Parameters& p, long steps, std::size_t chunk) {
  const scene::Specimen specimen = scene::read_specimen(p);
  const mixture::MaterialLaw law = mixture::read_material_law(p);
  const mca::RunConfig cfg = mca::read_mca_parameters(p);
  const mca::PreparedMap prepared = mca::prepare_phase_map(p);
  std::printf("cermet-mca --bench: %s, d = %.3g um, %ld steps per case, %d thread(s)\n",
              p.text("scene.kind").c_str(), cfg.automaton_size_m * 1e6, steps, opts.threads);
  nlohmann::json cases = nlohmann::json::array();
  for (const bool full : {false, true}) {
    mca::ModelOptions mo;
    mo.automaton_size_m = cfg.automaton_size_m;
    mca::Model model = mca::build_model(prepared.map, law, specimen, mo);
    auto scenario = mca::make_scenario(p, specimen);
    mca::SolverSettings st = cfg.solver;
    st.effects.plasticity = st.effects.fracture = st.effects.contact = full;
    st.threads = opts.threads;
    st.min_chunk_automata = chunk;
    scenario->setup(model, st);
    mca::Solver solver(model, st);
    solver.run_steps(steps);
    double loop = 0;
    for (double s : solver.stage_seconds()) loop += s;
    const double rate = double(steps) * double(model.automaton_count()) / loop;
    const double bytes = double(model.memory_bytes()) / double(model.automaton_count());
    std::printf(
        "\n%s: %zu automata, %zu pairs, %.0f bytes/automaton\n  %.3g automaton-steps/s "
        "(%.3f s for %ld steps)\n%s",
        full ? "full physics (plasticity + fracture + contacts)" : "elastic only",
        model.automaton_count(), model.pairs.size(), bytes, rate, loop, steps,
        solver.timing_report().c_str());
    cases.push_back({{"case", full ? "full" : "elastic"},
                     {"automata", model.automaton_count()},
                     {"pairs", model.pairs.size()},
                     {"bytes_per_automaton", bytes},
                     {"automaton_steps_per_s", rate},
                     {"steps", steps},
                     {"threads", opts.threads},
                     {"loop_time_s", loop}});
  }
  std::cout << "\n" << nlohmann::json{{"bench", cases}}.dump(2) << "\n";
  return io::kExitOk;
}

int run(const cli::CommonOptions& opts, const io::Parameters& p, const po::variables_map& vm) {
  const long chunk = vm["sweep-chunk"].as<long>();
  if (chunk < 1)
    throw io::InputError(io::input_message("command line", "--sweep-chunk",
                                           std::to_string(chunk) + " is not positive", ">= 1"));
  if (vm.count("bench")) return bench(opts, p, vm["bench-steps"].as<long>(), std::size_t(chunk));
  mca::RunOptions ro;
  ro.quiet = opts.quiet;
  ro.threads = opts.threads;
  ro.sweep_chunk_automata = std::size_t(chunk);
  if (vm.count("restart")) ro.restart_file = vm["restart"].as<std::string>();
  ro.resume = vm.count("resume") > 0;
  if (!ro.restart_file.empty() && ro.resume)
    throw io::InputError(io::input_message("command line", "--resume", "given with --restart",
                                           "one of --restart FILE and --resume"));
  try {
    mca::run_scene(p, opts.out, ro);
  } catch (const mca::RunInterrupted& e) {
    std::fprintf(stderr, "cermet-mca: %s; continue with --restart %s\n", e.what(),
                 e.file().c_str());
    return mca::kExitCheckpointed;
  }
  if (!opts.quiet)
    std::fprintf(stderr, "cermet-mca: wrote %s\n", (opts.out / "summary.json").c_str());
  return io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program;
  program.name = "cermet-mca";
  program.description =
      "Movable-cellular-automaton simulation of a TiC-NiCr cermet specimen (three-point bending, "
      "uniaxial tension/compression, patch test) with many-body elastic-plastic automata and "
      "Drucker-Prager bond breakage. Exit code 75: the run wrote a checkpoint and stopped "
      "(SIGTERM, "
      "SIGINT or checkpoint.stop_at_step); continue it with --restart.";
  program.sample_runs =
      "  cermet-mca --scene data/scenes/three_point_bending.ini --out out/bending\n"
      "  cermet-mca --scene data/scenes/uniaxial_tension.ini --set uniaxial.velocity_m_per_s=2\n"
      "  cermet-mca --scene data/scenes/three_point_bending.ini --bench --threads 2\n"
      "  cermet-mca --scene data/scenes/three_point_bending.ini --set checkpoint.every_minutes=10 "
      "--out out/bending\n"
      "  cermet-mca --scene data/scenes/three_point_bending.ini --restart "
      "out/bending/checkpoint.h5 "
      "--out out/bending\n";
  program.declare = mca::declare_scene_parameters;
  program.extra_options = [](po::options_description& d) {
    d.add_options()("bench", "measure automaton-steps per second (elastic and full physics)")(
        "bench-steps", po::value<long>()->default_value(1000), "steps per --bench case")(
        "sweep-chunk", po::value<long>()->default_value(512),
        "automata per chunk of the fused time-step sweep, at least (speed only: the scalar solver "
        "gives bitwise the same results for any value)")(
        "restart", po::value<std::string>(),
        "continue the run from this checkpoint (written for the same scene by this build; the "
        "continued run is bitwise the uninterrupted one)")(
        "resume",
        "continue from the run's own checkpoint (checkpoint.file) if it has one that fits, else "
        "start from the beginning");
  };
  program.body = run;
  return cli::run_program(program, argc, argv);
}
