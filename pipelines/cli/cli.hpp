#pragma once
// The command-line contract shared by every cermet executable (docs/theory/file-contract.md §2–§3):
//   --scene FILE, --set section.key=value (repeatable), --out DIR, --threads N, --quiet, --help,
//   plus --help-scene (every scene key with default, range and help) and --version (version, git
//   commit, deal.II, HDF5, Boost, compiler, and where the data is found).
// run_program() turns io::InputError into exit code 2 and io::NumericalError into 3, each with a
// one-line message on stderr.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "cermet/io/parameters.hpp"

namespace cermet::cli {

struct CommonOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides;
  std::filesystem::path out = "out";
  int threads = 1;
  bool quiet = false;
};

struct Program {
  std::string name;         ///< "cermet-mca"
  std::string description;  ///< one paragraph for --help
  std::string sample_runs;  ///< "Sample runs:" block for --help
  /// Declares the scene keys the program understands.
  std::function<void(io::ParameterSchema&)> declare;
  /// Extra options of this program (optional).
  std::function<void(boost::program_options::options_description&)> extra_options;
  /// The program body: receives the parsed options and the validated parameters.
  std::function<int(const CommonOptions&, const io::Parameters&,
                    const boost::program_options::variables_map&)>
      body;
  /// Positional arguments' name (e.g. "command") or empty.
  std::string positional;
  bool needs_scene = false;  ///< --scene is required
  bool echo = true;          ///< echo the resolved scene on stderr (off: a command reads no scene)
};

/// Parses, validates, echoes the resolved options (unless --quiet) and runs the body.
int run_program(const Program& program, int argc, char** argv);

/// Prints "name: resolved options" lines to stderr.
void echo_parameters(const std::string& program, const CommonOptions& opts,
                     const io::Parameters& params);

}  // namespace cermet::cli
