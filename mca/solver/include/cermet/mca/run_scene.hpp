#pragma once
// One MCA run of a scene from start to finish, as cermet-mca does it: phase map (file, generated
// from [structure], or one phase), model, scenario, run, outputs and summary.json in `out_dir`.
// Studies and pipelines call this in-process (also under MPI: one run per call).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"
#include "cermet/mca/run.hpp"
#include "cermet/mixture/phase_map.hpp"

namespace cermet::mca {

/// Every scene key cermet-mca understands: specimen, materials and mixing laws, structure
/// generator, MCA, effects, output and scenario keys.
void declare_scene_parameters(io::ParameterSchema& schema);

struct PreparedMap {
  mixture::PhaseMap map;
  nlohmann::json info;  ///< where it came from (file, generated with its report, homogeneous)
};
/// The phase map a scene asks for.
PreparedMap prepare_phase_map(const io::Parameters& params);

/// Runs the scene into `out_dir` (staged: complete or nothing) and returns the summary it wrote;
/// a complete run removes its checkpoint file. With options.resume, continues from the run's own
/// checkpoint when it has one that fits (else says why on stderr and starts afresh). Throws
/// io::InputError / io::NumericalError like the executable, RunInterrupted (checkpoint.hpp) when a
/// signal stopped the run after its checkpoint.
nlohmann::json run_scene(const io::Parameters& params, const std::filesystem::path& out_dir,
                         const RunOptions& options);

}  // namespace cermet::mca
