#include "cermet/io/staged_output.hpp"

#include <chrono>
#include <fstream>
#include <random>
#include <system_error>
#include <vector>

#include <signal.h>
#include <unistd.h>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"

namespace cermet::io {

namespace fs = std::filesystem;

namespace {
constexpr const char* kStagingPrefix = ".staging-";

void remove_stale_staging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    // A staging folder of a process that no longer runs is left over from a crash.
    const std::string pid_text = name.substr(std::string(kStagingPrefix).size());
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0) fs::remove_all(entry.path(), ec);
  }
}
}  // namespace

StagedOutput::StagedOutput(fs::path out_dir) : out_dir_(std::move(out_dir)) {
  std::error_code ec;
  fs::create_directories(out_dir_, ec);
  if (ec || !fs::is_directory(out_dir_))
    throw InputError(input_message(out_dir_.string(), "--out", "cannot create the output folder",
                                   "a writable folder"));
  remove_stale_staging(out_dir_);
  staging_ = out_dir_ / (std::string(kStagingPrefix) + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  std::ofstream probe(staging_ / ".probe");
  if (ec || !probe)
    throw InputError(input_message(out_dir_.string(), "--out", "the output folder is not writable",
                                   "a writable folder"));
  probe.close();
  fs::remove(staging_ / ".probe", ec);
}

StagedOutput::~StagedOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
    // Leave DIR itself when it is empty and we made it: remove only if nothing else is inside.
    if (fs::is_empty(out_dir_, ec)) fs::remove(out_dir_, ec);
  }
}

fs::path StagedOutput::file(const std::string& name) const {
  const fs::path p = staging_ / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  return p;
}

void StagedOutput::commit(const nlohmann::json& summary) {
  std::error_code ec;
  fs::remove(out_dir_ / "summary.json", ec);  // no stale summary may describe a mixed folder
  {
    std::ofstream out(staging_ / "summary.json");
    out << summary.dump(2) << "\n";
    check_written(out, staging_ / "summary.json");
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(staging_))
    if (entry.is_regular_file() && entry.path().filename() != "summary.json")
      files.push_back(entry.path());
  for (const auto& f : files) {
    const fs::path target = out_dir_ / fs::relative(f, staging_);
    fs::create_directories(target.parent_path());
    fs::rename(f, target);
  }
  fs::rename(staging_ / "summary.json", out_dir_ / "summary.json");
  fs::remove_all(staging_, ec);
  committed_ = true;
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << text;
    try {
      check_written(out, tmp);
    } catch (const OutputError&) {
      std::error_code ec;
      fs::remove(tmp, ec);  // no half-written temp file left behind
      throw;
    }
  }
  fs::rename(tmp, path);
}

}  // namespace cermet::io
