#include "cli.hpp"

#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

#include "cermet/io/build_info.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/io/install_paths.hpp"

namespace cermet::cli {

namespace po = boost::program_options;

void echo_parameters(const std::string& program, const CommonOptions& opts,
                     const io::Parameters& params) {
  std::ostringstream os;
  os << program << ": scene " << (opts.scene.empty() ? "(defaults)" : opts.scene.string())
     << ", out " << opts.out.string() << ", threads " << opts.threads << "\n";
  // One line per section, so the whole resolved scene stays readable in a terminal.
  const nlohmann::json j = params.to_json();
  for (const auto& [section, keys] : j.items()) {
    os << "  [" << section << "]";
    for (const auto& [key, entry] : keys.items()) {
      os << " " << key << "=";
      const auto& v = entry["value"];
      os << (v.is_string() ? v.get<std::string>() : v.dump());
      if (entry.at("origin") != "default") os << "*";
    }
    os << "\n";
  }
  os << "  (* = set by the scene or --set; summary.json lists every value with its unit)\n";
  std::cerr << os.str();
}

namespace {
/// "program: kind: message" on stderr as one printable line of at most io::kMaxMessageBytes.
int report(const Program& program, const char* kind, const std::string& message, int code) {
  const std::string prefix = program.name + ": " + kind + ": ";
  const std::size_t room =
      io::kMaxMessageBytes > prefix.size() + 16 ? io::kMaxMessageBytes - prefix.size() : 16;
  std::fprintf(stderr, "%s%s\n", prefix.c_str(), io::printable(message, room).c_str());
  return code;
}
}  // namespace

int run_program(const Program& program, int argc, char** argv) {
  // One line per failure and no crash after it: HDF5's error stack silent for every caller, and
  // no exit-time clean-up of files a failed run left open (hdf5_file.hpp).
  io::h5::prepare_library_for_program();
  try {
    CommonOptions opts;
    po::options_description desc("Options");
    desc.add_options()("help,h", "show this help")(
        "version", "print the version, git commit, library versions, compiler and data folder")(
        "help-scene", "list every scene key with its default, accepted range and meaning")(
        "scene,s", po::value<std::string>(), "scene file (INI)")(
        "set", po::value<std::vector<std::string>>()->composing(),
        "override a scene key: --set section.key=value (repeatable)")(
        "out,o", po::value<std::string>()->default_value("out"), "output folder")(
        "threads,j", po::value<int>()->default_value(1), "worker threads (1 or more)")(
        "quiet,q", "no progress or echo on stderr");
    if (program.extra_options) program.extra_options(desc);
    po::positional_options_description pos;
    if (!program.positional.empty()) pos.add(program.positional.c_str(), -1);

    // "--set" with nothing after it, or with the next option after it, is a forgotten value:
    // say so, instead of what boost makes of it ("too many positional options").
    for (int k = 1; k < argc; ++k)
      if (std::strcmp(argv[k], "--set") == 0 && (k + 1 == argc || argv[k + 1][0] == '-'))
        throw io::InputError(io::input_message(
            "command line", "--set", "no section.key=value after it", "--set section.key=value"));
    po::variables_map vm;
    try {
      po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
      po::notify(vm);
    } catch (const po::error& e) {
      throw io::InputError(io::input_message("command line", "", e.what(), "see --help"));
    }
    io::ParameterSchema schema;
    if (program.declare) program.declare(schema);
    if (vm.count("help")) {
      std::cout << program.name << " — " << program.description << "\n\nUsage: " << program.name
                << " [options]" << (program.positional.empty() ? "" : " " + program.positional)
                << "\n\n"
                << desc << "\n";
      if (!program.sample_runs.empty())
        std::cout << "Sample runs:\n" << program.sample_runs << "\n";
      std::cout << "Exit codes: 0 success, 2 bad input, 3 numerical failure, 4 an output could "
                   "not be written.\n";
      return io::kExitOk;
    }
    if (vm.count("version")) {
      std::cout << io::version_text(program.name) << "  data: " << io::data_dir().string() << " ("
                << io::data_dir_origin()
                << ")\n  report scripts: " << io::report_scripts_dir().string() << "\n";
      return io::kExitOk;
    }
    if (vm.count("help-scene")) {
      std::cout << "Scene keys of " << program.name << ":\n" << schema.describe();
      return io::kExitOk;
    }
    if (vm.count("scene")) opts.scene = vm["scene"].as<std::string>();
    if (vm.count("set")) opts.overrides = vm["set"].as<std::vector<std::string>>();
    opts.out = vm["out"].as<std::string>();
    opts.threads = vm["threads"].as<int>();
    opts.quiet = vm.count("quiet") > 0;
    if (opts.threads < 1 || opts.threads > 256)
      throw io::InputError(io::input_message("command line", "--threads",
                                             std::to_string(opts.threads) + " is out of range",
                                             "1 ... 256"));
    if (program.needs_scene && opts.scene.empty())
      throw io::InputError(io::input_message("command line", "--scene", "no scene given",
                                             "a scene file, e.g. data/scenes/*.ini"));
    const io::Parameters params = io::Parameters::load(schema, opts.scene, opts.overrides);
    if (!opts.quiet && program.echo) echo_parameters(program.name, opts, params);
    return program.body(opts, params, vm);
  } catch (const io::InputError& e) {
    return report(program, "error", e.what(), io::kExitInputError);
  } catch (const io::NumericalError& e) {
    return report(program, "numerical failure", e.what(), io::kExitNumericalError);
  } catch (const io::OutputError& e) {
    return report(program, "output error", e.what(), io::kExitOutputError);
  } catch (const std::exception& e) {
    return report(program, "internal error", e.what(), 1);
  }
}

}  // namespace cermet::cli
