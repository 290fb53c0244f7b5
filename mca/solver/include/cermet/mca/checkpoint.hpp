#pragma once
// Checkpoint and restart of an MCA run (docs/user-guide.md, "Checkpoint and restart";
// docs/theory/checkpoint-restart.md). A checkpoint is one HDF5 file written at a step boundary
// through the project's checked HDF5 layer: every per-automaton, per-pair and per-contact array
// (the field lists of state.hpp), the cylinders, the solver's, scenario's and run driver's state
// streams (state_stream.hpp), and the files the run had staged so far (series.csv, pictures, the
// snapshot file). It is written to a temporary file, synced and renamed: a kill while writing
// leaves the previous checkpoint. A restart rebuilds the model and scenario from the scene, checks
// that the checkpoint belongs to this build, scene and model, and loads the state over them: the
// continued run is bitwise the uninterrupted one.
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cermet/io/errors.hpp"
#include "cermet/io/parameters.hpp"
#include "cermet/io/staged_output.hpp"
#include "cermet/mca/state_stream.hpp"

namespace cermet::mca {

class Solver;
class Scenario;

/// Exit code of a run that wrote a checkpoint and stopped before its end (a SIGTERM or SIGINT,
/// or checkpoint.stop_at_step): EX_TEMPFAIL of sysexits.h, "try again" — with --restart.
inline constexpr int kExitCheckpointed = 75;
/// The layout of the file; a checkpoint of another format version is refused.
inline constexpr std::uint64_t kCheckpointFormatVersion = 1;

struct CheckpointSettings {
  long every_steps = 0;        ///< 0: off
  double every_minutes = 0;    ///< wall time between checkpoints; 0: off
  std::filesystem::path file;  ///< empty: <out>/checkpoint.h5
  long stop_at_step = 0;       ///< write a checkpoint at this step and stop (0: off)
};

void declare_checkpoint_parameters(io::ParameterSchema& schema);
CheckpointSettings read_checkpoint_parameters(const io::Parameters& params);
/// The checkpoint file of a run into `out_dir`.
std::filesystem::path checkpoint_file(const CheckpointSettings& settings,
                                      const std::filesystem::path& out_dir);
/// Every scene key and value but the checkpoint.* keys, one per line: a checkpoint is accepted by
/// a scene with the same text only (the checkpoint keys may change between the sessions).
std::string checkpoint_scene_text(const io::Parameters& params);

/// A checkpoint that does not belong to this run (another build, format, scene or model, or not
/// a checkpoint): the message is one line naming the file and the reason (exit 2).
class CheckpointRefused : public io::InputError {
 public:
  using io::InputError::InputError;
};

/// The run wrote a checkpoint and stopped (a signal, or checkpoint.stop_at_step).
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted(const std::filesystem::path& file, long step, const std::string& cause);
  const std::filesystem::path& file() const { return file_; }
  long step() const { return step_; }

 private:
  std::filesystem::path file_;
  long step_;
};

/// SIGTERM and SIGINT set a flag while an instance lives (the run driver checks it after every
/// step); the previous handlers come back when it ends. A second signal of the same kind ends the
/// program at once (the handler is reset after the first): the checkpoint on disk stays valid.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal received (SIGTERM, SIGINT), or 0.
  static int pending();

 private:
  struct Saved;
  Saved* saved_;
};

struct CheckpointIdentity {
  std::string scene_text;      ///< checkpoint_scene_text()
  bool with_snapshots = true;  ///< the run writes snapshots.h5
};

struct CheckpointWriteReport {
  std::uintmax_t bytes = 0;
  double seconds = 0;
};

/// Writes the checkpoint of the run now (between steps) to `file`, atomically. `driver` holds the
/// run driver's state, saved. Throws io::OutputError when it cannot be written (nothing replaces
/// an earlier checkpoint then).
CheckpointWriteReport write_checkpoint(const std::filesystem::path& file,
                                       const CheckpointIdentity& identity, Solver& solver,
                                       Scenario& scenario, const StateStream& driver,
                                       const io::StagedOutput& out);

/// Loads the checkpoint `file` over a run built from the same scene (solver constructed, scenario
/// started): the model's arrays, the solver's and scenario's state, the staged files into `out`.
/// Returns the run driver's state stream, to load. Throws CheckpointRefused when the file is not a
/// checkpoint of this build, format, scene and model (found before anything is changed), and when
/// it is damaged (found while loading: the run must then be built afresh).
StateStream read_checkpoint(const std::filesystem::path& file, const CheckpointIdentity& identity,
                            Solver& solver, Scenario& scenario, const io::StagedOutput& out);

}  // namespace cermet::mca
