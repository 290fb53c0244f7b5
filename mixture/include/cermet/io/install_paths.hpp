#pragma once
// Where a program finds what it ships with, so that an installed tree can be moved: first an
// environment variable, then the installed layout relative to the running program
// (<prefix>/bin/cermet-x → <prefix>/share/cermet/...), then the source tree the build came from
// (a build tree's programs run without installing). data_dir() (parameters.hpp) follows the same
// rule for the materials and scenes.
#include <filesystem>

namespace cermet::io {

/// The folder of the running program (/proc/self/exe), or the current folder if unknown.
std::filesystem::path program_dir();

/// The report and plot scripts (make_report.py, plot_*.py): $CERMET_REPORT_DIR, else
/// <prefix>/share/cermet/report beside an installed program, else the source tree's
/// pipelines/report.
std::filesystem::path report_scripts_dir();

/// Which of the three places data_dir() took: "environment", "installed" or "source tree"
/// (reported by --version).
const char* data_dir_origin();

}  // namespace cermet::io
