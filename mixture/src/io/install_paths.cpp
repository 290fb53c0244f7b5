#include "cermet/io/install_paths.hpp"

#include <cstdlib>
#include <system_error>

#include "cermet/io/parameters.hpp"

// Generated at configure time (mixture/CMakeLists.txt): the installed folders relative to the
// installed programs' folder, and the source tree's folders for a build tree.
#include "cermet_build_config.h"

namespace cermet::io {

namespace fs = std::filesystem;

namespace {

/// The installed folder `relative` to the program's folder if it holds `marker`, else empty.
fs::path installed(const char* relative, const char* marker) {
  const fs::path dir = (program_dir() / relative).lexically_normal();
  std::error_code ec;
  return fs::exists(dir / marker, ec) ? dir : fs::path();
}

}  // namespace

fs::path program_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

fs::path data_dir() {
  if (const char* env = std::getenv("CERMET_DATA_DIR")) return env;
  // An installed program's own data comes first: a source tree that moved on since the install
  // must not change what the installed program computes.
  if (fs::path p = installed(CERMET_DATA_FROM_BIN, "materials"); !p.empty()) return p;
  return CERMET_SOURCE_DATA_DIR;
}

fs::path report_scripts_dir() {
  if (const char* env = std::getenv("CERMET_REPORT_DIR")) return env;
  if (fs::path p = installed(CERMET_REPORT_FROM_BIN, "make_report.py"); !p.empty()) return p;
  return CERMET_SOURCE_REPORT_DIR;
}

const char* data_dir_origin() {
  if (std::getenv("CERMET_DATA_DIR")) return "environment";
  return installed(CERMET_DATA_FROM_BIN, "materials").empty() ? "source tree" : "installed";
}

}  // namespace cermet::io
