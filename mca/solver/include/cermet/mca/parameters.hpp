#pragma once
// Scene keys of the MCA solver ([mca], [effects], [output]) and the run configuration read from
// them. Units in key names; values converted to SI here.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"
#include "cermet/mca/checkpoint.hpp"
#include "cermet/mca/mass_scaling.hpp"
#include "cermet/mca/solver.hpp"

namespace cermet::mca {

struct RunConfig {
  SolverSettings solver;
  MassScalingSettings mass_scaling;  ///< applied to the model before the solver (run.cpp)
  double automaton_size_m = 0.3e-6;
  std::string material_source = "map";  ///< map | binder | ceramic
  std::filesystem::path phase_map;      ///< HDF5 phase map (material_source = map)
  double end_time_s = 0;                ///< 0: the scenario decides
  long max_steps = 0;                   ///< 0: no limit
  int series_points = 400;              ///< rows of series.csv over the run
  int snapshot_count = 5;               ///< HDF5 snapshots over the run (plus the last state)
  int energy_check_interval = 200;      ///< steps between energy/blow-up checks
  std::uint64_t seed = 1;
  std::string time_step_safety_origin = "scene";  ///< where k was set, for its input errors
  CheckpointSettings checkpoint;
  std::string scene_text;  ///< checkpoint_scene_text(): what a checkpoint must have been made for
};

void declare_mca_parameters(io::ParameterSchema& schema);
RunConfig read_mca_parameters(const io::Parameters& params);
nlohmann::json to_json(const RunConfig& c);

}  // namespace cermet::mca
