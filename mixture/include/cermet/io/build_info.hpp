#pragma once
// What a program was built from: the project version and git commit, the libraries it was
// compiled against (deal.II, HDF5, Boost) and the compiler. `--version` prints it, every
// summary.json carries it as "build", and the pipeline's report shows it.
#include <string>

#include <nlohmann/json.hpp>

namespace cermet::io {

struct BuildInfo {
  std::string version;           ///< the project version, "0.1.0"
  std::string git_commit;        ///< short commit of the source tree; empty outside git
  bool source_modified = false;  ///< tracked files differed from the commit when it was built
  std::string deal_ii;           ///< deal.II version, or "not built" without the FE module
  std::string hdf5;
  std::string boost;
  std::string compiler;    ///< "GNU 12.2.0"
  std::string build_type;  ///< "Release"
};

/// The facts of this build (fixed when it was compiled).
const BuildInfo& build_info();

/// {"version", "git_commit", "source_modified", "deal.II", "HDF5", "Boost", "compiler",
/// "build_type"}.
nlohmann::json to_json(const BuildInfo& info);

/// The text `--version` prints: "<program> <version>+<commit>" on the first line, then one
/// "  component: version" line each.
std::string version_text(const std::string& program);

}  // namespace cermet::io
