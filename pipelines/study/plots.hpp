#pragma once
// Plots by matplotlib scripts in pipelines/report/, run with Debian's /usr/bin/python3 (the
// python3 on PATH may lack matplotlib). A missing interpreter or matplotlib skips the plots with
// one line; the tables stay.
#include <filesystem>
#include <string>
#include <vector>

namespace cermet::study {

struct PlotOutcome {
  bool made = false;
  std::string note;  ///< why not, when not
};

/// Runs the report script `script` with `args` ($CERMET_PYTHON or /usr/bin/python3; the script
/// from io::report_scripts_dir(): $CERMET_REPORT_DIR, the installed share/cermet/report, or the
/// source tree's pipelines/report).
PlotOutcome run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace cermet::study
