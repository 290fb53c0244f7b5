#pragma once
// The scene of one run, cut out of the pipeline's scene: every key the run's program declares,
// with the pipeline's resolved value, then the stage's overrides (the phase map the structure
// stage made, the problem an FE run solves, ...). The text is written beside the run's outputs
// (scene.ini: `cermet-mca --scene scene.ini` repeats the run) and is what its input hash is made
// of.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "cermet/io/parameters.hpp"

namespace cermet::pipeline {

/// Key → value text; std::nullopt leaves the key out (e.g. no phase map: a homogeneous beam).
using Overrides = std::map<std::string, std::optional<std::string>>;

/// Sectioned INI text of the keys of `program` resolved by `params` (given or default), with
/// `overrides` replacing, adding or removing values. An override of a key `program` does not
/// declare is a programming error (std::logic_error): the program would reject the scene.
std::string program_scene(const io::Parameters& params, const io::ParameterSchema& program,
                          const Overrides& overrides, const std::string& header_comment);

/// 64-bit FNV-1a of `text`, 16 hex digits: change detection of inputs, not security.
std::string hash_text(const std::string& text);
/// Hash of a file's bytes (an executable: a rebuilt program does not reuse its old outputs);
/// "missing" when it cannot be read.
std::string hash_file(const std::filesystem::path& file);

/// The hash of a scene text together with the contents of the files its path keys name (a
/// material file edited in place changes the hash, its name unchanged) — except files under
/// `made_under`: those the pipeline made itself, which the hashes of earlier stages stand for
/// (and which may not exist yet when the hash decides whether a stage reruns).
std::string scene_hash(const std::string& scene_text, const io::ParameterSchema& program,
                       const std::filesystem::path& made_under);

}  // namespace cermet::pipeline
