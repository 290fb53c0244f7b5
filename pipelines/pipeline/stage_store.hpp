#pragma once
// Where a stage keeps its outputs and how a rerun knows they are still good: OUT/<stage>/ with
// stage.json written last (hash of the inputs, the runs, the stage's results). A stage folder
// without stage.json belongs to an interrupted or failed run and is never reused.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace cermet::pipeline {

class StageStore {
 public:
  StageStore(std::filesystem::path out_dir, std::string stage);

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& stage() const { return stage_; }

  /// The record of a complete earlier run of the stage (null when there is none).
  nlohmann::json record() const;
  /// The record when it is complete, made from inputs of this hash, and every run it lists still
  /// has its summary.json; else null.
  nlohmann::json reusable(const std::string& hash) const;

  /// Empties the folder for a fresh run (stage.json first, so that an interruption never leaves a
  /// record next to half the outputs). Refuses (io::InputError) a folder that exists but was not
  /// made by cermet-pipeline.
  void reset() const;
  /// Writes stage.json atomically: the stage is complete.
  void commit(const nlohmann::json& record) const;

 private:
  std::filesystem::path dir_;
  std::string stage_;
};

}  // namespace cermet::pipeline
