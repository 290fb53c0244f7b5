// The rate study's evaluation on synthetic records: Student-t spreads against tabulated values,
// changes inside the seed spread are not resolved, a change beyond it makes a speed unacceptable,
// the chosen speed stops at the first unacceptable one, and an event present at one speed only
// counts as a change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "study/rate.hpp"

namespace {

using namespace cermet;
using nlohmann::json;

json record(double strength, json critical, double energy, const std::string& dir = "runs/x") {
  return {{"status", "complete"},
          {"run_dir", dir},
          {"summary",
           {{"results",
             {{"strength_normalized", strength},
              {"critical_angle_deg", critical},
              {"fracture_energy_normalized_deg", energy},
              {"kinetic_to_external_work_at_peak", 0.01},
              {"load_linearity", {{"r2", 0.999}, {"max_deviation_fraction", 0.004}}}}}}}};
}

TEST(StudyRate, StudentQuantilesAndSpread) {
  // The t quantiles themselves are tested in test_study_statistics.cpp; t(2) = 4.303 (table).
  const json s = study::seed_spread({1.0, 2.0, 3.0});
  EXPECT_NEAR(s["std"].get<double>(), 1.0, 1e-12);  // sample std of 1, 2, 3
  EXPECT_NEAR(s["ci95_half_width"].get<double>(), 4.303 / std::sqrt(3.0), 1e-3);
  EXPECT_TRUE(study::seed_spread({1.0})["std"].is_null());  // one seed: no spread
}

TEST(StudyRate, ChangesInsideTheSpreadAreNotResolved) {
  const std::vector<study::Axis> axes = {{"bending.velocity_m_per_s", {"0.4", "2", "4"}}};
  // Reference 1.00; 2 m/s within the spread (std of 1.00, 1.04, 0.96 = 0.04); 4 m/s beyond.
  const std::vector<json> records = {record(1.00, 3.0, 4.0), record(1.03, 3.05, 4.1),
                                     record(1.10, 3.1, 4.2)};
  // The fastest run (1.10) with two extra seeds 1.06 and 1.14: std 0.04 for the strength.
  const std::vector<json> spread = {record(1.06, 3.0, 4.0), record(1.14, 3.2, 4.4)};
  const json ev = study::evaluate_rate(axes, records, spread, 2, 0.05);
  ASSERT_EQ(ev["rows"].size(), 3u);
  const json& s2 = ev["rows"][1]["metrics"]["strength_normalized"];
  EXPECT_NEAR(s2["change"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(s2["seed_std"].get<double>(), 0.04, 1e-12);
  EXPECT_FALSE(s2["resolved"].get<bool>());
  EXPECT_TRUE(ev["rows"][2]["metrics"]["strength_normalized"]["resolved"].get<bool>());
  EXPECT_TRUE(ev["speeds"][1]["acceptable"].get<bool>());
  EXPECT_FALSE(ev["speeds"][2]["acceptable"].get<bool>());
  EXPECT_DOUBLE_EQ(ev["chosen_speed_m_per_s"].get<double>(), 2.0);
  EXPECT_NEAR(
      ev["speeds"][2]["largest_relative_change"]["fracture_energy_normalized_deg"].get<double>(),
      0.05, 1e-12);
  EXPECT_DOUBLE_EQ(ev["rows"][0]["diagnostics"]["load_linearity_r2"].get<double>(), 0.999);
}

TEST(StudyRate, ChoiceStopsAtTheFirstUnacceptableSpeedAndNullEventsCount) {
  const std::vector<study::Axis> axes = {{"bending.velocity_m_per_s", {"0.4", "1", "2", "4"}},
                                         {"interface.strength_ratio", {"0.7", "2.5"}}};
  // Plan order: speed outermost, then the ratio. No spread seeds: the 5 % tolerance decides.
  std::vector<json> records = {
      record(1.0, 1.0, 1.0),  record(2.0, nullptr, 8.0),   // 0.4 m/s
      record(1.0, 1.0, 1.0),  record(2.0, 5.0, 8.0),       // 1 m/s: a critical angle appears
      record(1.01, 1.0, 1.0), record(2.0, nullptr, 8.1),   // 2 m/s: within 5 %
      record(1.0, 1.0, 1.2),  record(2.0, nullptr, 8.0)};  // 4 m/s: energy +20 %
  const json ev = study::evaluate_rate(axes, records, {}, 0, 0.05);
  // Rows run group by group (all speeds of ratio 0.7, then of 2.5): row 5 is 1 m/s at 2.5.
  EXPECT_TRUE(ev["rows"][5]["metrics"]["critical_angle_deg"]["resolved"].get<bool>());
  EXPECT_FALSE(ev["speeds"][1]["acceptable"].get<bool>());
  EXPECT_TRUE(ev["speeds"][2]["acceptable"].get<bool>());  // acceptable alone, but after 1 m/s
  EXPECT_DOUBLE_EQ(ev["chosen_speed_m_per_s"].get<double>(), 0.4);
  EXPECT_EQ(ev["rows"][4]["group"]["interface.strength_ratio"], "2.5");
  const std::string csv = study::rate_csv(axes, ev);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);  // header + 8 rows
}

}  // namespace
