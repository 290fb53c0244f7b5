// The comparison's checks (pipelines/compare/checks.hpp) on small synthetic records: which value
// each check reads, that it compares the magnitude where the record holds a signed difference,
// that a missing quantity fails rather than passes, and that the plastic-zone check exists only
// for an elastic-plastic scene.
#include <gtest/gtest.h>

#include "compare/checks.hpp"

using cermet::compare::CheckTolerances;
using nlohmann::json;

namespace {

json bending_record(double l2, double pearson, double iou, double load_difference) {
  return {{"sigma_int", {{"relative_l2", l2}, {"pearson", pearson}}},
          {"plastic", {{"compared_region", {{"intersection_over_union", iou}}}}},
          {"load_curve", {{"relative_difference_at_angle", load_difference}}}};
}

const json* find(const json& checks, const std::string& prefix) {
  for (const auto& c : checks)
    if (c["name"].get<std::string>().rfind(prefix, 0) == 0) return &c;
  return nullptr;
}

}  // namespace

TEST(CompareChecks, BendingChecksReadTheirValuesAndTolerances) {
  json checks = json::array();
  cermet::compare::add_bending_checks(checks, "narrow", bending_record(0.10, 0.95, 0.7, -0.04),
                                      CheckTolerances{}, "2", true);
  ASSERT_EQ(checks.size(), 4u);
  const json* l2 = find(checks, "sigma_int relative L2");
  ASSERT_NE(l2, nullptr);
  EXPECT_EQ((*l2)["value"], 0.10);
  EXPECT_EQ((*l2)["tolerance"], 0.15);
  EXPECT_EQ((*l2)["relation"], "<=");
  EXPECT_TRUE((*l2)["passed"]);
  EXPECT_NE((*l2)["name"].get<std::string>().find("narrow"), std::string::npos);
  EXPECT_TRUE((*find(checks, "sigma_int Pearson"))["passed"]);
  EXPECT_TRUE((*find(checks, "plastic zone intersection"))["passed"]);
  // The load difference is signed in the record; the check holds its magnitude.
  const json* load = find(checks, "mandrel force");
  EXPECT_DOUBLE_EQ((*load)["value"].get<double>(), 0.04);
  EXPECT_TRUE((*load)["passed"]);
}

TEST(CompareChecks, EachBendingCheckFailsBeyondItsTolerance) {
  json checks = json::array();
  cermet::compare::add_bending_checks(checks, "wide", bending_record(0.16, 0.89, 0.49, -0.11),
                                      CheckTolerances{}, "2", true);
  ASSERT_EQ(checks.size(), 4u);
  for (const auto& c : checks) EXPECT_FALSE(c["passed"]) << c["name"];
}

TEST(CompareChecks, PlasticZoneIsCheckedOnlyInAnElasticPlasticScene) {
  json checks = json::array();
  cermet::compare::add_bending_checks(checks, "narrow", bending_record(0.1, 0.95, 0.7, 0.0),
                                      CheckTolerances{}, "2", false);
  EXPECT_EQ(checks.size(), 3u);
  EXPECT_EQ(find(checks, "plastic zone"), nullptr);
}

TEST(CompareChecks, AMissingQuantityFails) {
  // A record without the load curve or the correlation (a stage that produced no value): the
  // checks exist, carry no value and fail.
  json checks = json::array();
  cermet::compare::add_bending_checks(checks, "narrow", {{"sigma_int", {{"relative_l2", 0.1}}}},
                                      CheckTolerances{}, "2", true);
  ASSERT_EQ(checks.size(), 3u);  // no plastic record, no plastic check
  EXPECT_TRUE((*find(checks, "sigma_int relative L2"))["passed"]);
  EXPECT_FALSE((*find(checks, "sigma_int Pearson"))["passed"]);
  EXPECT_FALSE((*find(checks, "mandrel force"))["passed"]);
  json ratios = json::array();
  cermet::compare::add_gradient_ratio_checks(ratios, json::object(), CheckTolerances{});
  ASSERT_EQ(ratios.size(), 2u);
  for (const auto& c : ratios) EXPECT_FALSE(c["passed"]) << c["name"];
}

TEST(CompareChecks, GradientRatioRveAndMultiscaleChecks) {
  const CheckTolerances tol;
  json checks = json::array();
  cermet::compare::add_gradient_ratio_checks(
      checks, {{"mca", {{"ratio_narrow_to_wide", 0.63}}}, {"fe", {{"ratio_narrow_to_wide", 2.1}}}},
      tol);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_FALSE((*find(checks, "interface gradient narrow / wide, MCA"))["passed"]);
  EXPECT_TRUE((*find(checks, "interface gradient narrow / wide, FE"))["passed"]);

  json rve = json::array();
  cermet::compare::add_rve_checks(rve, "wide",
                                  {{"youngs_modulus_GPa", {{"relative_difference", -0.06}}},
                                   {"hardening_slope_GPa", {{"relative_difference", 0.2}}}},
                                  tol);
  ASSERT_EQ(rve.size(), 2u);
  EXPECT_DOUBLE_EQ((*find(rve, "RVE effective Young"))["value"].get<double>(), 0.06);
  EXPECT_FALSE((*find(rve, "RVE effective Young"))["passed"]);  // 6 % > 5 %
  EXPECT_TRUE((*find(rve, "RVE hardening slope"))["passed"]);   // 20 % <= 25 %

  json ms = json::array();
  cermet::compare::add_multiscale_check(ms, "narrow", {{"ratio_fe_to_mca", 0.97}}, tol);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_NEAR(ms[0]["value"].get<double>(), 0.03, 1e-12);
  EXPECT_TRUE(ms[0]["passed"]);
}
