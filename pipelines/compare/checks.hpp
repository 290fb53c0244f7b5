#pragma once
// The comparison's checks: which compared quantity is held to which tolerance, and why
// (docs/theory/bending-test.md §5a). Each function reads the records compare_bending,
// interface_gradient_ratios, compare_rve and compare_stiffness return and appends its checks
// (make_check: {name, value, relation, tolerance, passed, why}) to `checks`. A quantity that is
// missing from its record becomes a check with no value, which fails.
#include <string>

#include <nlohmann/json.hpp>

namespace cermet::compare {

/// The tolerances of the checks ([compare] keys of the pipeline scene).
struct CheckTolerances {
  double max_relative_l2 = 0.15;
  double min_correlation = 0.9;
  double min_gradient_ratio = 1.5;
  double max_modulus_difference = 0.05;
  double max_stiffness_difference = 0.05;
  double min_plastic_iou = 0.5;
  double max_load_difference = 0.10;
  double max_hardening_slope_difference = 0.25;
};

/// σ_int L2 and correlation, the plastic-zone overlap (only when `plastic_scene`: an elastic
/// run has no zone to compare) and the mandrel force of one interface's bending comparison.
/// `smoothing_length_d` is quoted in the reason of the L2 check.
void add_bending_checks(nlohmann::json& checks, const std::string& interface,
                        const nlohmann::json& bending, const CheckTolerances& tolerances,
                        const std::string& smoothing_length_d, bool plastic_scene);
/// The narrow/wide interface-gradient ratio of each solver's field (paper Fig. 8).
void add_gradient_ratio_checks(nlohmann::json& checks, const nlohmann::json& ratios,
                               const CheckTolerances& tolerances);
/// The RVE's effective Young's modulus and hardening slope of one interface.
void add_rve_checks(nlohmann::json& checks, const std::string& interface, const nlohmann::json& rve,
                    const CheckTolerances& tolerances);
/// The homogeneous FE beam's bending stiffness against the MCA specimen's, one interface.
void add_multiscale_check(nlohmann::json& checks, const std::string& interface,
                          const nlohmann::json& multiscale, const CheckTolerances& tolerances);

}  // namespace cermet::compare
