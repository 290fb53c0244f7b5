#include "pipeline/stage_store.hpp"

#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/io/staged_output.hpp"

namespace cermet::pipeline {

namespace fs = std::filesystem;

namespace {
/// Marks a folder as cermet-pipeline's, so that reset() never empties a folder it did not make.
constexpr const char* kMarker = ".cermet-pipeline-stage";
}  // namespace

StageStore::StageStore(fs::path out_dir, std::string stage)
    : dir_(std::move(out_dir) / stage), stage_(std::move(stage)) {}

nlohmann::json StageStore::record() const {
  std::ifstream in(dir_ / "stage.json");
  if (!in) return nullptr;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("status", "") != "complete" || j.value("stage", "") != stage_) return nullptr;
    return j;
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

nlohmann::json StageStore::reusable(const std::string& hash) const {
  nlohmann::json r = record();
  if (r.is_null() || r.value("hash", "") != hash) return nullptr;
  for (const auto& run : r.value("runs", nlohmann::json::array()))
    if (!fs::exists(dir_ / run.value("name", "") / "summary.json")) return nullptr;
  return r;
}

void StageStore::reset() const {
  std::error_code ec;
  if (fs::exists(dir_)) {
    if (!fs::exists(dir_ / kMarker) && !fs::exists(dir_ / "stage.json") && !fs::is_empty(dir_, ec))
      throw io::InputError(
          io::input_message(dir_.string(), "--out", "exists and was not made by cermet-pipeline",
                            "an --out folder whose stage folders cermet-pipeline made (or none)"));
    fs::remove(dir_ / "stage.json", ec);
    fs::remove_all(dir_, ec);
    if (ec)
      throw io::InputError(io::input_message(
          dir_.string(), "--out", "cannot be emptied: " + ec.message(), "a writable folder"));
  }
  fs::create_directories(dir_, ec);
  if (ec)
    throw io::InputError(io::input_message(
        dir_.string(), "--out", "cannot be created: " + ec.message(), "a writable folder"));
  std::ofstream marker(dir_ / kMarker);
  marker << "made by cermet-pipeline; emptied when the stage reruns\n";
  io::check_written(marker, dir_ / kMarker);
}

void StageStore::commit(const nlohmann::json& record) const {
  io::write_text_atomically(dir_ / "stage.json", record.dump(2) + "\n");
}

}  // namespace cermet::pipeline
