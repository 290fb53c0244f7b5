#include "study/plots.hpp"

#include <sys/wait.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "cermet/io/install_paths.hpp"

namespace cermet::study {

namespace fs = std::filesystem;

namespace {

/// The scripts' exit code for "matplotlib cannot be imported".
constexpr int kNoMatplotlib = 4;

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

PlotOutcome run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* python_env = std::getenv("CERMET_PYTHON");
  const std::string python = python_env ? python_env : "/usr/bin/python3";
  const fs::path script_path = io::report_scripts_dir() / script;
  PlotOutcome out;
  if (!fs::exists(python)) {
    out.note = python + " not found (apt install python3-matplotlib)";
    return out;
  }
  if (!fs::exists(script_path)) {
    out.note = "plot script " + script_path.string() + " not found";
    return out;
  }
  // The script's stderr goes to a file: "no matplotlib" becomes our one line, and a real failure
  // is shown by its last line rather than a traceback in the middle of the progress lines.
  const fs::path log =
      fs::temp_directory_path() / ("cermet_plot_" + std::to_string(::getpid()) + ".log");
  std::string cmd = shell_quote(python) + " " + shell_quote(script_path.string());
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " 2> " + shell_quote(log.string());
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::string last_line;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) last_line = line;
  }
  std::error_code ec;
  fs::remove(log, ec);
  if (code == 0) {
    out.made = true;
  } else if (code == kNoMatplotlib) {
    out.note = python + " has no matplotlib (apt install python3-matplotlib)";
  } else {
    out.note = script + " failed (exit " + std::to_string(code) + ")" +
               (last_line.empty() ? "" : ": " + last_line);
  }
  return out;
}

}  // namespace cermet::study
