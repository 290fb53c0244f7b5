#pragma once
// The run driver shared by every scenario: time loop, energy checks, series.csv, breaks.csv,
// HDF5+XDMF snapshots, progress on stderr, and the results block of summary.json.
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
};

/// Runs `scenario` on `model` into `out` (staged: nothing is final until the caller commits).
/// Throws io::NumericalError on NaN or energy blow-up. Returns the summary's results block.
nlohmann::json run_simulation(Model& model, Scenario& scenario, const RunConfig& config,
                              const io::StagedOutput& out, const RunOptions& options);

}  // namespace cermet::mca
