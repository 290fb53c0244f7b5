#pragma once
// The text of a load program (`uniaxial.program`, `bending.program`; docs/theory/load-programs.md):
// comma-separated entries, each one of
//   <number>               move to this waypoint of the scene's coordinate (grip strain, angle)
//   hold <number> ns|us    stay at rest this long
//   repeat <n>             do the entries since the start (or the previous repeat) n times in all
// e.g. "0.01, hold 200 ns, 0.0082, repeat 3" loads, holds, unloads, three times.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/mca/velocity_program.hpp"

namespace cermet::mca {

struct LoadProgramLimits {
  double min_waypoint = 0, max_waypoint = 0;  ///< accepted range of a waypoint
  long max_repeat = 1000;                     ///< largest n of a repeat
  std::size_t max_steps = 10000;              ///< entries after the repeats are expanded
  double max_hold_s = 1e-3;                   ///< longest hold
};

/// Parses `text` into steps (waypoints as written, holds in seconds). Throws
/// std::invalid_argument with a message naming the entry when an entry is not one of the forms,
/// a value is out of range, or there is no waypoint.
std::vector<VelocityProgram::Step> parse_load_program(const std::string& text,
                                                      const LoadProgramLimits& limits);

/// The accepted form, for the message of an input error ("waypoints in [lo, hi], ...").
std::string load_program_form(const LoadProgramLimits& limits, const std::string& unit);

/// The accepted form for an error of the sequence (a repeated waypoint, a move shorter than its
/// transitions of `ramp_key`).
std::string load_program_sequence_form(const LoadProgramLimits& limits, const std::string& unit,
                                       const std::string& ramp_key);

/// The program's block of summary.json: its text, the waypoints as written (under
/// `waypoint_key`), when each is reached, the holds and the end (μs).
nlohmann::json program_summary(const VelocityProgram& program, const std::string& text,
                               const std::string& waypoint_key,
                               const std::vector<double>& waypoints);

}  // namespace cermet::mca
