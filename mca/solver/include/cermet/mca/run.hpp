#pragma once
// The run driver shared by every scenario: time loop, energy checks, series.csv, breaks.csv,
// HDF5+XDMF snapshots, progress on stderr, and the results block of summary.json.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cermet/io/staged_output.hpp"
#include "cermet/mca/parameters.hpp"
#include "cermet/mca/scenario.hpp"

namespace cermet::mca {

struct RunOptions {
  bool quiet = false;
  int threads = 1;
  bool write_snapshots = true;
  std::size_t sweep_chunk_automata = 512;  ///< SolverSettings::min_chunk_automata (speed only)
  /// Continue from this checkpoint (checkpoint.hpp); refused (CheckpointRefused) unless it was
  /// written by this build for this scene.
  std::filesystem::path restart_file;
  /// Continue from the run's own checkpoint file (checkpoint.file) when there is one; when it is
  /// refused, say so on stderr and start from the beginning (run_scene does).
  bool resume = false;
};

/// Runs `scenario` on `model` into `out` (staged: nothing is final until the caller commits).
/// Throws io::NumericalError on NaN or energy blow-up, RunInterrupted after writing the checkpoint
/// a signal or checkpoint.stop_at_step asked for. Returns the summary's results block.
nlohmann::json run_simulation(Model& model, Scenario& scenario, const RunConfig& config,
                              const io::StagedOutput& out, const RunOptions& options);

}  // namespace cermet::mca
