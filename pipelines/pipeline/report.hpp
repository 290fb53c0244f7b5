#pragma once
// The report stage: report.json (every number of the comparison with the tolerance it is checked
// against, the inputs, the versions, the files the pictures come from) and report.html, made by
// pipelines/report/make_report.py with matplotlib (/usr/bin/python3, or $CERMET_PYTHON). The
// HTML embeds its pictures, so that it opens offline and survives being mailed on its own.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cermet/io/parameters.hpp"

namespace cermet::pipeline {

struct ReportInputs {
  std::filesystem::path out_dir;               ///< the pipeline's --out
  const io::Parameters* params = nullptr;      ///< the pipeline's scene
  nlohmann::json records;                      ///< stage → its stage.json record so far
  std::optional<std::filesystem::path> sweep;  ///< a cermet-study sweep folder (Fig. 6)
};

/// Writes report.json, report.html and figures/ into `dir` (staged; summary.json last) and
/// returns the stage's results ({"report_html", "report_json", "plots", ...}). Without Python or
/// matplotlib the HTML still comes, with the tables and without the plots, and says why.
nlohmann::json write_report(const ReportInputs& inputs, const std::filesystem::path& dir);

/// The report script's text (part of the report stage's inputs: a new script remakes the report).
std::string report_script_text();

}  // namespace cermet::pipeline
