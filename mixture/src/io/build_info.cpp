#include "cermet/io/build_info.hpp"

#include <sstream>

// Both generated in the build tree (mixture/CMakeLists.txt): cermet_git_commit.h at every build
// (CERMET_GIT_COMMIT, CERMET_GIT_MODIFIED), cermet_build_config.h at configure time (versions,
// compiler).
#include "cermet_build_config.h"
#include "cermet_git_commit.h"

namespace cermet::io {

const BuildInfo& build_info() {
  static const BuildInfo info{CERMET_VERSION,         CERMET_GIT_COMMIT,   CERMET_GIT_MODIFIED,
                              CERMET_DEAL_II_VERSION, CERMET_HDF5_VERSION, CERMET_BOOST_VERSION,
                              CERMET_COMPILER,        CERMET_BUILD_TYPE};
  return info;
}

nlohmann::json to_json(const BuildInfo& info) {
  return {{"version", info.version},
          {"git_commit", info.git_commit},
          {"source_modified", info.source_modified},
          {"deal.II", info.deal_ii},
          {"HDF5", info.hdf5},
          {"Boost", info.boost},
          {"compiler", info.compiler},
          {"build_type", info.build_type}};
}

std::string version_text(const std::string& program) {
  const BuildInfo& b = build_info();
  std::ostringstream os;
  os << program << " " << b.version;
  if (!b.git_commit.empty()) os << "+" << b.git_commit;
  os << "\n  git commit: " << (b.git_commit.empty() ? "unknown (not built from git)" : b.git_commit)
     << (b.source_modified ? " with local changes" : "") << "\n  deal.II: " << b.deal_ii
     << "\n  HDF5: " << b.hdf5 << "\n  Boost: " << b.boost << "\n  compiler: " << b.compiler
     << "\n  build type: " << b.build_type << "\n";
  return os.str();
}

}  // namespace cermet::io
