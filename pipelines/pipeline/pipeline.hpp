#pragma once
// cermet-pipeline as a library: the stages of the data flow (docs/theory/file-contract.md §1) on
// one scene,
//
//   mixture → structure → mca → fe → compare → report
//
// each into OUT/<stage>/ with the hash of the inputs that made it (OUT/<stage>/stage.json).
// A stage whose inputs — its runs' scenes, the files they name, and the hashes of the stages
// before it — are unchanged is reused and said so; a changed key reruns its stage and every
// stage after it. [pipeline] stages lists what the scene needs; a stage not listed is not run,
// and a listed stage that needs one that is not listed takes its complete outputs from OUT.
//
// The structure, MCA and FE runs are child processes of cermet-structure, cermet-mca and
// cermet-fe (pipeline/jobs.hpp), each with the scene file it leaves in OUT/<stage>/scenes; the
// mixture, comparison and report stages run in-process.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"

namespace cermet::pipeline {

/// Every key of cermet-structure, cermet-mca and cermet-fe, plus [pipeline] and [compare].
void declare_pipeline_parameters(io::ParameterSchema& schema);

struct PipelineOptions {
  std::filesystem::path out = "out";
  int threads = 1;  ///< runs at a time (each child process runs on one thread)
  bool quiet = false;
  /// Where cermet-structure, cermet-mca and cermet-fe are (default: beside this executable).
  std::filesystem::path bin_dir;
};

/// A stage's cermet-mca run wrote its checkpoint and stopped (its exit code 75:
/// checkpoint.stop_at_step): the same command again continues it from there.
class StageInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the stages the scene lists and returns the pipeline's summary (also written to
/// OUT/summary.json, last). Throws io::InputError (a bad scene, or a run that reported one),
/// io::NumericalError (a run that ended with exit code 3) and StageInterrupted.
nlohmann::json run_pipeline(const io::Parameters& params, const PipelineOptions& options);

}  // namespace cermet::pipeline
