#pragma once
// What the [pipeline] and [compare] sections of a scene ask for, read once and checked before any
// stage runs (a bad key must fail with exit 2 before minutes of simulation, not after).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cermet/io/parameters.hpp"
#include "compare/checks.hpp"
#include "compare/comparison.hpp"

namespace cermet::pipeline {

/// The stages in data-flow order (docs/theory/file-contract.md §1).
const std::vector<std::string>& stage_order();

/// The stages `stage` reads outputs of.
std::vector<std::string> stage_needs(const std::string& stage);

/// The comparison's tolerances ([compare] keys; compare/checks.hpp).
using Tolerances = compare::CheckTolerances;

struct Config {
  std::vector<std::string> stages;      ///< listed, in data-flow order
  std::vector<std::string> interfaces;  ///< "narrow", "wide"
  bool rve = true;
  bool multiscale = true;
  bool rve_plasticity =
      true;  ///< the RVE runs are elastic-plastic whatever effects.plasticity says
  std::array<double, 4> rve_window_um{};  ///< x0, y0, width, height (needed by rve, multiscale)
  std::optional<double> rve_automaton_size_um;
  std::array<double, 2> stiffness_window_deg{0.2, 2.0};
  bool multiscale_mca_height = true;  ///< FE beam of the MCA specimen's effective height
  std::optional<std::filesystem::path> sweep;
  compare::BendingComparisonSettings bending;  ///< geometry and smoothing of the comparison
  Tolerances tolerances;

  bool listed(const std::string& stage) const;
};

void declare_pipeline_keys(io::ParameterSchema& schema);
/// Reads [pipeline] and [compare] with the scene's geometry; throws io::InputError naming the key.
Config read_config(const io::Parameters& params);

}  // namespace cermet::pipeline
