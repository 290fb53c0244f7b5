#pragma once
// Pieces every summary.json carries: program, version, build provenance, wall time, host facts.
#include <string>

#include <nlohmann/json.hpp>

namespace cermet::io {

/// The project version (from CMake) and, when built from git, the commit.
std::string version_string();

/// {"program", "version", "build" (build_info.hpp), "wall_time_s", "threads", "status"} — the
/// common header of summaries.
nlohmann::json summary_header(const std::string& program, double wall_time_s, int threads);

}  // namespace cermet::io
