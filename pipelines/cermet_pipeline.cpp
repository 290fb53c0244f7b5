// cermet-pipeline — the README's main job: one command from a scene to a report.
//
//   mixture → structure → MCA → FE → comparison → report
//
// 1. read the scene: every key of cermet-structure, cermet-mca and cermet-fe, plus [pipeline]
//    (the stages, the interface kinds, the RVE and multiscale parts) and [compare] (smoothing,
//    region, tolerances) — a bad key fails here, before anything runs (exit 2);
// 2. run the listed stages in data-flow order, each into OUT/<stage>/ with the hash of its
//    inputs: an unchanged stage is reused and said so, a changed key reruns its stage and the
//    stages after it; the structure, MCA and FE runs are child processes of the contract
//    executables (--threads of them at a time);
// 3. print the path of the report (OUT/report/report.html).
#include <cstdio>

#include "cermet/io/errors.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cli/cli.hpp"
#include "pipeline/pipeline.hpp"

namespace {

using namespace cermet;
namespace po = boost::program_options;

int run(const cli::CommonOptions& opts, const io::Parameters& params, const po::variables_map&) {
  pipeline::PipelineOptions o;
  o.out = opts.out;
  o.threads = opts.threads;
  o.quiet = opts.quiet;
  nlohmann::json summary;
  try {
    summary = pipeline::run_pipeline(params, o);
  } catch (const pipeline::StageInterrupted& e) {
    std::fprintf(stderr, "cermet-pipeline: %s\n", e.what());
    return mca::kExitCheckpointed;
  }
  std::size_t failed = 0, checks = 0;
  for (const auto& c : summary.value("checks", nlohmann::json::array())) {
    ++checks;
    if (!c.value("passed", false)) ++failed;
  }
  if (!opts.quiet && checks > 0)
    std::fprintf(stderr, "cermet-pipeline: %zu of %zu checks within tolerance\n", checks - failed,
                 checks);
  // The report's path is the last line on stdout, even with --quiet: scripts take it from there.
  if (summary.contains("report"))
    std::printf("%s\n", summary["report"].get<std::string>().c_str());
  else
    std::printf("%s\n", (opts.out / "summary.json").c_str());
  return io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Program program;
  program.name = "cermet-pipeline";
  program.description =
      "runs the stages a scene lists - mixture, structure, MCA, FE, comparison, report - each "
      "into OUT/<stage>/ with the hash of its inputs (unchanged stages are reused), and prints the "
      "path of the report: MCA vs FE stress-intensity maps at the pre-fracture angle on narrow "
      "and wide interfaces, the RVE's effective properties and the multiscale stiffness loop.";
  program.sample_runs =
      "  cermet-pipeline --scene data/scenes/default.ini --out out/default --threads 2\n"
      "  cermet-pipeline --scene data/scenes/default.ini --out out/default \\\n"
      "                  --set compare.smoothing_length_d=4      # reruns compare and report only\n"
      "  cermet-pipeline --scene data/scenes/default.ini --set pipeline.stages=structure,mca\n";
  program.declare = pipeline::declare_pipeline_parameters;
  program.body = run;
  program.needs_scene = true;
  return cli::run_program(program, argc, argv);
}
