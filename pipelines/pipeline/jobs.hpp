#pragma once
// The runs of a stage as child processes of the contract executables (cermet-structure,
// cermet-mca, cermet-fe: docs/theory/file-contract.md §1), up to N at a time. Processes rather than
// in-process calls: each run is exactly what a user gets from the command line with the scene file
// it leaves in its folder, the runs of a stage use both cores without sharing a solver's state
// (deal.II and MPI are initialised once per process), and a crash or exit code of one run is its
// own.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace cermet::pipeline {

struct Job {
  std::string name;                ///< "mca/bending_narrow"
  std::vector<std::string> after;  ///< names of jobs of the same batch that must finish first
  std::filesystem::path program;   ///< executable
  std::vector<std::string> args;   ///< arguments (without the program)
  std::filesystem::path log;       ///< stdout and stderr of the run go here
  /// Called just before launch, after the jobs in `after` have finished (writes inputs derived
  /// from their outputs); may throw io::InputError.
  std::function<void()> prepare;
};

struct JobResult {
  std::string name;
  int exit_code =
      0;  ///< 0 ok, 2 input error, 3 numerical trouble, 4 output error, other: crash (-signal)
  double wall_s = 0;
  std::string last_error_line;  ///< the last line of the log that names an error
};

/// Runs `jobs` with at most `parallel` at a time, in list order as their dependencies allow.
/// After the first failure no new job starts (the running ones finish). `on_event` gets one
/// line per start and finish. Returns the results of the jobs that ran.
/// SIGINT or SIGTERM while the jobs run is forwarded to every running child; once they are
/// reaped the process ends by that signal (no new job starts). Each child is started with
/// PR_SET_PDEATHSIG = SIGTERM: it dies with the calling thread's process even when that is
/// killed by SIGKILL. Call it from the main thread (the death signal follows the spawning thread).
std::vector<JobResult> run_jobs(std::vector<Job> jobs, int parallel,
                                const std::function<void(const std::string&)>& on_event);

/// The folder of the running executable (where its sibling programs are installed).
std::filesystem::path executable_dir();

}  // namespace cermet::pipeline
