#include "compare/checks.hpp"

#include <cmath>

#include "compare/comparison.hpp"

namespace cermet::compare {

namespace {

/// The number at `value`, NaN when it is absent or not a number (null for a NaN in JSON).
double number_or_nan(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : NAN;
}

/// The object at `record[key]`, an empty one when there is none (a record of a failed stage).
const nlohmann::json& member(const nlohmann::json& record, const char* key) {
  static const nlohmann::json empty = nlohmann::json::object();
  return record.is_object() && record.contains(key) ? record[key] : empty;
}

}  // namespace

void add_bending_checks(nlohmann::json& checks, const std::string& k, const nlohmann::json& bending,
                        const CheckTolerances& tol, const std::string& smoothing_length_d,
                        bool plastic_scene) {
  const auto& s = member(bending, "sigma_int");
  checks.push_back(make_check(
      "sigma_int relative L2, MCA vs FE, " + k, number_or_nan(member(s, "relative_l2")),
      "<=", tol.max_relative_l2,
      "the pre-fracture stress-intensity maps of the two solvers agree after smoothing at " +
          smoothing_length_d +
          " d (the MCA value is an automaton average) away from the load points"));
  checks.push_back(make_check("sigma_int Pearson correlation, MCA vs FE, " + k,
                              number_or_nan(member(s, "pearson")), ">=", tol.min_correlation,
                              "the two maps put the highs and lows in the same places"));
  // The plastic zones are compared where the scene is elastic-plastic (an elastic run has none in
  // either solver, and nothing to compare).
  const auto& plastic = member(bending, "plastic");
  if (plastic_scene && plastic.is_object() && !plastic.empty())
    checks.push_back(make_check(
        "plastic zone intersection over union, MCA vs FE, " + k,
        number_or_nan(member(member(plastic, "compared_region"), "intersection_over_union")),
        ">=", tol.min_plastic_iou,
        "both solvers yield in the same places: zones whose boundaries differ by about the "
        "smoothing length on a zone a few smoothing lengths wide overlap by IoU ~0.5; no plastic "
        "point in either solver leaves nothing to compare (fails)"));
  checks.push_back(make_check(
      "mandrel force at the comparison angle |MCA / FE - 1|, " + k,
      std::abs(
          number_or_nan(member(member(bending, "load_curve"), "relative_difference_at_angle"))),
      "<=", tol.max_load_difference,
      "the same map carries the same load: the RVE modulus check allows 5 % between the solvers' "
      "elasticity, and the MCA's dynamic load rings about the quasi-static one by up to ~6 % at "
      "the default speed (docs/theory/loading-rate.md)"));
}

void add_gradient_ratio_checks(nlohmann::json& checks, const nlohmann::json& ratios,
                               const CheckTolerances& tol) {
  const auto ratio_check = [&](const char* key, const std::string& what) {
    checks.push_back(make_check(
        "interface gradient narrow / wide, " + what,
        number_or_nan(member(member(ratios, key), "ratio_narrow_to_wide")),
        ">=", tol.min_gradient_ratio,
        "paper Fig. 8: a wide graded zone lowers the stress gradient at the interface 2-3x; "
        "checked at >= 1.5x in MCA and FE alike (the one operator, the same derivative length and "
        "paths for both fields)"));
  };
  ratio_check("mca", "MCA field (median of path maxima)");
  ratio_check("fe", "FE field (median of path maxima)");
}

void add_rve_checks(nlohmann::json& checks, const std::string& k, const nlohmann::json& rve,
                    const CheckTolerances& tol) {
  checks.push_back(make_check(
      "RVE effective Young's modulus |MCA / FE - 1|, " + k,
      std::abs(number_or_nan(member(member(rve, "youngs_modulus_GPa"), "relative_difference"))),
      "<=", tol.max_modulus_difference,
      "the MCA reproduces the homogenised elastic response of the same window"));
  checks.push_back(make_check(
      "RVE hardening slope |MCA / FE - 1|, " + k,
      std::abs(number_or_nan(member(member(rve, "hardening_slope_GPa"), "relative_difference"))),
      "<=", tol.max_hardening_slope_difference,
      "the slope after yield is ~3 % of the modulus (8-13 GPa against ~300 GPa), a small "
      "difference of stresses: the 5 % modulus tolerance and the MCA's yielding of whole automata "
      "(a binder ligament yields in steps of one automaton) widen it to 25 %"));
}

void add_multiscale_check(nlohmann::json& checks, const std::string& k,
                          const nlohmann::json& multiscale, const CheckTolerances& tol) {
  checks.push_back(make_check(
      "multiscale bending stiffness |FE homogeneous / MCA - 1|, " + k,
      std::abs(number_or_nan(member(multiscale, "ratio_fe_to_mca")) - 1.0),
      "<=", tol.max_stiffness_difference,
      "the RVE's effective properties predict the heterogeneous specimen's initial bending "
      "stiffness"));
}

}  // namespace cermet::compare
