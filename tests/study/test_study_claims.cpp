// The paper's claims on synthetic run tables (sweep.csv text): each claim clearly reproduced,
// clearly not reproduced and not resolved (overlapping intervals, n = 1), the unfailed-specimen
// lower bound, and missing parts. The intervals are checked against hand computations with
// tabulated Student-t quantiles (t_{0.975,2} = 4.302653, t_{0.975,4} = 2.776445).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "study/claims.hpp"
#include "study/compare_parts.hpp"

namespace {

using namespace cermet;
using nlohmann::json;

/// A synthetic sweep.csv: the varied keys, seed, status and any result columns.
class TableText {
 public:
  explicit TableText(std::vector<std::string> keys) : keys_(std::move(keys)) {}
  /// One run; a metric given as "" is an empty cell.
  TableText& run(std::vector<std::string> values, long seed,
                 std::map<std::string, std::string> cells, std::string status = "complete") {
    for (const auto& [k, v] : cells)
      if (std::find(columns_.begin(), columns_.end(), k) == columns_.end()) columns_.push_back(k);
    rows_.push_back({std::move(values), seed, std::move(cells), std::move(status)});
    return *this;
  }
  /// Three seeds with every metric scaled by 0.98, 1, 1.02 (mean unchanged, cv 0.02).
  TableText& three(std::vector<std::string> values, std::map<std::string, double> metrics,
                   std::map<std::string, std::string> extra = {}) {
    for (long seed = 1; seed <= 3; ++seed) {
      std::map<std::string, std::string> cells = extra;
      for (const auto& [k, v] : metrics) cells[k] = num(v * (1.0 + 0.02 * double(seed - 2)));
      run(values, seed, cells);
    }
    return *this;
  }
  std::string text() const {
    std::ostringstream os;
    os << "index";
    for (const auto& k : keys_) os << "," << k;
    os << ",seed,status";
    for (const auto& c : columns_) os << "," << c;
    os << "\n";
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      os << i;
      for (const auto& v : rows_[i].values) os << "," << v;
      os << "," << rows_[i].seed << "," << rows_[i].status;
      for (const auto& c : columns_) {
        const auto it = rows_[i].cells.find(c);
        os << "," << (it == rows_[i].cells.end() ? "" : it->second);
      }
      os << "\n";
    }
    return os.str();
  }
  study::RunTable table() const { return study::RunTable::parse(text(), "synthetic"); }
  static std::string num(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.12g", x);
    return b;
  }

 private:
  struct Row {
    std::vector<std::string> values;
    long seed;
    std::map<std::string, std::string> cells;
    std::string status;
  };
  std::vector<std::string> keys_;
  std::vector<std::string> columns_;
  std::vector<Row> rows_;
};

const char* const kRatio = "interface.strength_ratio";
const char* const kStrength = "strength_normalized";
const char* const kAngle = "critical_angle_deg";
const char* const kEnergy = "fracture_energy_normalized_deg";
const char* const kShare = "interface_share";

/// Half-width of ln(ratio) of two three-seed samples at cv 0.02: t_{0.975,4} sqrt(2 0.02^2 / 3).
const double kH3 = 2.776445 * std::sqrt(2.0 * 0.0004 / 3.0);

json claim(const json& doc, const std::string& id) {
  for (const auto& c : doc["claims"])
    if (c["id"] == id) return c;
  return json();
}

bool has_hint(const json& c, const std::string& text) {
  return c["hint"].get<std::string>().find(text) != std::string::npos;
}

/// fig6 at ratios 0.5 and 2.5 with the given means at 2.5 (at 0.5: strength 0.6, angle 1,
/// energy 1, share 0.9), three seeds at cv 0.02.
study::Parts fig6(double strength, double angle, double energy) {
  TableText t({kRatio});
  t.three({"0.5"}, {{kStrength, 0.6}, {kAngle, 1.0}, {kEnergy, 1.0}, {kShare, 0.9}},
          {{"specimen_failed", "true"}});
  t.three({"2.5"}, {{kStrength, strength}, {kAngle, angle}, {kEnergy, energy}, {kShare, 0.05}},
          {{"specimen_failed", "true"}});
  return {{"fig6", t.table()}};
}

TEST(StudyClaims, RunTableReadsQuotedAndEmptyCells) {
  const auto t =
      study::RunTable::parse("a,b,c\n1.0,\"x, \"\"y\"\"\",\ntrue,,false\n\n", "synthetic");
  ASSERT_EQ(t.rows(), 2u);  // the blank last line is no row
  EXPECT_EQ(t.cell(0, "b"), "x, \"y\"");
  EXPECT_DOUBLE_EQ(t.number(0, "a"), 1.0);
  EXPECT_TRUE(std::isnan(t.number(0, "c")));  // an empty cell
  EXPECT_TRUE(std::isnan(t.number(0, "b")));  // text is no number
  EXPECT_DOUBLE_EQ(t.number(1, "a"), 1.0);    // true reads as 1
  EXPECT_DOUBLE_EQ(t.number(1, "c"), 0.0);
  EXPECT_EQ(t.cell(0, "absent"), "");
  EXPECT_THROW(study::RunTable::parse("a,b\n1,2,3\n", "synthetic"), io::InputError);
}

TEST(StudyClaims, SamplesTakeFinalAnglesAsLowerBoundsAndLeaveFailedRunsOut) {
  // Seed 1 has no critical angle (final angle 12 stands in, a lower bound); seed 2 failed as a
  // run; seed 3 has its angle 6. Points match "2.5" written as "2.50". Mean (12 + 6) / 2 = 9.
  TableText t({kRatio});
  t.run({"2.50"}, 1,
        {{kAngle, ""}, {"final_angle_deg", "12"}, {"specimen_failed", "false"}, {kEnergy, "30"}});
  t.run({"2.50"}, 2, {}, "failed");
  t.run({"2.50"}, 3,
        {{kAngle, "6"}, {"final_angle_deg", "7"}, {"specimen_failed", "true"}, {kEnergy, "20"}});
  const study::Parts parts = {{"fig6", t.table()}};
  const auto a = study::sample_at(parts, "fig6", {{kRatio, "2.5"}}, kAngle);
  EXPECT_EQ(a.sample.n, 2);
  EXPECT_DOUBLE_EQ(a.sample.mean, 9.0);
  EXPECT_EQ(a.lower_bounds, 1);
  EXPECT_EQ(a.failed_runs, 1);
  EXPECT_EQ(a.seeds, (std::vector<long>{1, 3}));
  // The unfailed specimen's energy is a lower bound too (integrated only to the angle limit).
  EXPECT_EQ(study::sample_at(parts, "fig6", {{kRatio, "2.5"}}, kEnergy).lower_bounds, 1);
  const std::vector<long> only3 = {3};
  EXPECT_EQ(study::sample_at(parts, "fig6", {{kRatio, "2.5"}}, kAngle, &only3).sample.n, 1);
  EXPECT_TRUE(study::sample_at(parts, "fig8", {}, kAngle).part_missing);
}

TEST(StudyClaims, C1StrengthRatioReproducedNotReproducedNotResolved) {
  // 1.2 / 0.6 = 2 at cv 0.02 and three seeds: [2 e^-h, 2 e^h] = [1.91, 2.09] inside [1.5, 3].
  json c = claim(study::evaluate_claims(fig6(1.2, 8.0, 10.0)), "C1");
  EXPECT_EQ(c["verdict"], "reproduced");
  EXPECT_NEAR(c["value"].get<double>(), 2.0, 1e-12);
  // 1e-5: the tabulated quantile's 7 digits.
  EXPECT_NEAR(c["interval"][0].get<double>(), 2.0 * std::exp(-kH3), 1e-5);
  EXPECT_NEAR(c["interval"][1].get<double>(), 2.0 * std::exp(kH3), 1e-5);
  EXPECT_FALSE(c.contains("reason"));
  EXPECT_EQ(c["points"][1]["n"], 3);
  // 2.4 / 0.6 = 4: [3.82, 4.19] lies wholly above 3.
  c = claim(study::evaluate_claims(fig6(2.4, 8.0, 10.0)), "C1");
  EXPECT_EQ(c["verdict"], "not reproduced");
  EXPECT_TRUE(has_hint(c, "lies above 3")) << c.dump();
  EXPECT_EQ(c["reason"], "");
  // 0.9 / 0.6 = 1.5 exactly on the bound: [1.43, 1.57] straddles 1.5.
  c = claim(study::evaluate_claims(fig6(0.9, 8.0, 10.0)), "C1");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_TRUE(has_hint(c, "straddles the bound 1.5")) << c.dump();
  // n = 1 at 2.5: no interval, whatever the ratio of the means (2).
  TableText t({kRatio});
  t.three({"0.5"}, {{kStrength, 0.6}});
  t.run({"2.5"}, 1, {{kStrength, "1.2"}});
  c = claim(study::evaluate_claims({{"fig6", t.table()}}), "C1");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_NEAR(c["value"].get<double>(), 2.0, 1e-12);
  EXPECT_TRUE(c["interval"].is_null());
  EXPECT_TRUE(has_hint(c, "n = 1 at fig6 strength_ratio=2.5")) << c.dump();
}

TEST(StudyClaims, C2C3ExactRatiosOfAnOrderOfMagnitude) {
  // Angle x10 ([9.56, 10.5] in [5, 20]): reproduced; energy x30 ([28.7, 31.4] above 20): not.
  const json doc = study::evaluate_claims(fig6(1.2, 10.0, 30.0));
  EXPECT_EQ(claim(doc, "C2")["verdict"], "reproduced");
  EXPECT_FALSE(claim(doc, "C2").contains("bound"));
  EXPECT_EQ(claim(doc, "C3")["verdict"], "not reproduced");
  // Angle x5 exactly on the lower bound: straddles it.
  EXPECT_EQ(claim(study::evaluate_claims(fig6(1.2, 5.0, 10.0)), "C2")["verdict"], "not resolved");
}

/// fig6 where no specimen at 2.5 fails by the angle limit: critical angle empty, the final angle
/// (`final_deg`, cv 0.02) stands in; energy `energy` of unfailed specimens.
study::Parts unfailed_fig6(double final_deg, double energy) {
  TableText t({kRatio});
  t.three({"0.5"}, {{kStrength, 0.6}, {kAngle, 1.0}, {kEnergy, 1.0}},
          {{"specimen_failed", "true"}});
  t.three({"2.5"}, {{kStrength, 1.2}, {"final_angle_deg", final_deg}, {kEnergy, energy}},
          {{"specimen_failed", "false"}, {kAngle, ""}});
  return {{"fig6", t.table()}};
}

TEST(StudyClaims, UnfailedSpecimensGiveLowerBounds) {
  // Final angle 12 over angle 1: the lower bound [11.5, 12.6] lies inside [5, 20]: "at least 5x"
  // is shown, "at most 20x" is not, so the claim is not resolved and the hint says why.
  json doc = study::evaluate_claims(unfailed_fig6(12.0, 10.0));
  json c = claim(doc, "C2");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_EQ(c["bound"], "lower");
  EXPECT_EQ(c["points"][0]["lower_bounds"], 3);
  EXPECT_TRUE(has_hint(c, "3 of 3 specimen(s) at fig6 strength_ratio=2.5 had not failed"));
  EXPECT_TRUE(has_hint(c, "staying below 20 is not shown")) << c.dump();
  EXPECT_EQ(c["ours"].get<std::string>().rfind(">= 12", 0), 0u) << c["ours"];
  // Energy 10 of unfailed specimens: the same rule.
  EXPECT_EQ(claim(doc, "C3")["bound"], "lower");
  EXPECT_EQ(claim(doc, "C3")["verdict"], "not resolved");
  // Final angle 24: the bound [22.9, 25.1] already exceeds 20 — the true ratio only more so.
  c = claim(study::evaluate_claims(unfailed_fig6(24.0, 10.0)), "C2");
  EXPECT_EQ(c["verdict"], "not reproduced");
  EXPECT_TRUE(has_hint(c, "already lies above 20")) << c.dump();
  // Final angle 3: a lower bound [2.87, 3.14] below 5 says nothing — the true ratio may be inside.
  c = claim(study::evaluate_claims(unfailed_fig6(3.0, 10.0)), "C2");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_TRUE(has_hint(c, "says nothing")) << c.dump();
}

/// fig6 over the seven ratios with these interface shares (cv 0.02, three seeds).
study::Parts shares(const std::vector<double>& s) {
  const std::vector<std::string> ratios = {"0.5", "0.7", "1.0", "1.3", "1.6", "2.0", "2.5"};
  TableText t({kRatio});
  for (std::size_t i = 0; i < ratios.size(); ++i) t.three({ratios[i]}, {{kShare, s[i]}});
  return {{"fig6", t.table()}};
}

TEST(StudyClaims, C4ModeChangeAndC5IntactInterfaces) {
  // Share intervals are mean x (1 -+ t_{0.975,2} 0.02 / sqrt 3) = mean x (1 -+ 0.050).
  // 0.9, 0.8 wholly above 0.5; 0.3, 0.2, 0.1, 0.05 wholly below; first below at 1.0 (0.45
  // x 1.05 = 0.47 < 0.5). The share at 2.5, [0.0475, 0.0525], lies inside [0, 0.1].
  json doc = study::evaluate_claims(shares({0.9, 0.8, 0.45, 0.3, 0.2, 0.1, 0.05}));
  json c = claim(doc, "C4");
  EXPECT_EQ(c["verdict"], "reproduced") << c.dump();
  EXPECT_EQ(c["first_ratio_below_half"], "1.0");
  ASSERT_EQ(c["shares"].size(), 7u);
  EXPECT_NEAR(c["shares"][1]["interval"][0].get<double>(), 0.8 - 4.302653 * 0.016 / std::sqrt(3.0),
              1e-6);  // std of 0.8 x {0.98, 1, 1.02} = 0.016
  EXPECT_EQ(claim(doc, "C5")["verdict"], "reproduced");
  // At 0.7 the share 0.2 lies wholly below 0.5: not reproduced. At 2.5 the share 0.3 lies wholly
  // above 0.1: C5 not reproduced.
  doc = study::evaluate_claims(shares({0.9, 0.2, 0.45, 0.3, 0.2, 0.1, 0.3}));
  EXPECT_EQ(claim(doc, "C4")["verdict"], "not reproduced");
  EXPECT_EQ(claim(doc, "C5")["verdict"], "not reproduced");
  // At 1.6 the share 0.49: [0.465, 0.514] straddles 0.5: not resolved, and named.
  c = claim(study::evaluate_claims(shares({0.9, 0.8, 0.6, 0.55, 0.49, 0.1, 0.05})), "C4");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_TRUE(has_hint(c, "ratio 1.6")) << c.dump();
  EXPECT_EQ(c["first_ratio_below_half"], "2.0");
  // A share 0.08 at 2.5: [0.076, 0.084] inside [0, 0.1].
  EXPECT_EQ(
      claim(study::evaluate_claims(shares({0.9, 0.8, 0.6, 0.55, 0.4, 0.1, 0.08})), "C5")["verdict"],
      "reproduced");
}

TEST(StudyClaims, C5ShareIntervalIsClippedToZero) {
  // Shares 0, 0, 0.06 at 2.5: mean 0.02, std 0.0346, raw interval 0.02 -+ 0.086 = [-0.066,
  // 0.106]: straddles 0.1 whatever the clipping, so not resolved; the reported low end is 0.
  TableText t({kRatio});
  for (long s = 1; s <= 3; ++s) t.run({"2.5"}, s, {{kShare, s == 3 ? "0.06" : "0"}});
  const json c = claim(study::evaluate_claims({{"fig6", t.table()}}), "C5");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_DOUBLE_EQ(c["interval"][0].get<double>(), 0.0);
  EXPECT_TRUE(has_hint(c, "straddles the bound 0.1")) << c.dump();
}

/// fig8: narrow vs wide, gradient and hardening slope (three seeds, cv 0.02); `cracked` wide
/// runs with broken bonds before the comparison angle.
study::Parts fig8(double gradient_ratio, double hardening_ratio, int cracked = 0) {
  TableText t({"interface.kind"});
  t.three({"narrow"},
          {{"gradient_path_max_median_MPa_per_um", 100.0 * gradient_ratio},
           {"hardening_slope_per_deg", 0.2}},
          {{"gradient_broken_bonds", "0"}});
  for (long seed = 1; seed <= 3; ++seed) {
    const double f = 1.0 + 0.02 * double(seed - 2);
    t.run({"wide"}, seed,
          {{"gradient_path_max_median_MPa_per_um", TableText::num(100.0 * f)},
           {"hardening_slope_per_deg", TableText::num(0.2 * hardening_ratio * f)},
           {"gradient_broken_bonds", seed <= cracked ? "4" : "0"}});
  }
  return {{"fig8", t.table()}};
}

TEST(StudyClaims, C6GradientAndC8HardeningSlope) {
  // Gradient narrow/wide 2.5 ([2.39, 2.62] in [2, 3]); slope 1.35 ([1.29, 1.41] in [1.25, 1.45]).
  json doc = study::evaluate_claims(fig8(2.5, 1.35));
  EXPECT_EQ(claim(doc, "C6")["verdict"], "reproduced");
  EXPECT_NEAR(claim(doc, "C6")["value"].get<double>(), 2.5, 1e-12);
  EXPECT_EQ(claim(doc, "C8")["verdict"], "reproduced");
  // Gradient 1.2 ([1.15, 1.26] below 2) and slope 1.1 ([1.05, 1.15] below 1.25): not reproduced.
  doc = study::evaluate_claims(fig8(1.2, 1.1));
  EXPECT_EQ(claim(doc, "C6")["verdict"], "not reproduced");
  EXPECT_EQ(claim(doc, "C8")["verdict"], "not reproduced");
  // Slope 1.25 on the bound: straddles it. Two cracked wide runs are flagged, not dropped (n = 3).
  doc = study::evaluate_claims(fig8(2.5, 1.25, 2));
  EXPECT_EQ(claim(doc, "C8")["verdict"], "not resolved");
  const json c6 = claim(doc, "C6");
  EXPECT_TRUE(has_hint(c6, "2 run(s) had broken bonds before the comparison angle")) << c6.dump();
  EXPECT_EQ(c6["points"][1]["n"], 3);
}

/// fig6 (narrow) and wide_linear (0.8 um) at ratio 0.7: wide over narrow = `f` per metric.
study::Parts wide_and_narrow(double fs, double fa, double fe) {
  TableText narrow({kRatio});
  narrow.three({"0.7"}, {{kStrength, 0.6}, {kAngle, 1.0}, {kEnergy, 2.0}},
               {{"specimen_failed", "true"}});
  TableText wide({"interface.width_um", kRatio});
  wide.three({"0.8", "0.7"}, {{kStrength, 0.6 * fs}, {kAngle, 1.0 * fa}, {kEnergy, 2.0 * fe}},
             {{"specimen_failed", "true"}});
  return {{"fig6", narrow.table()}, {"wide_linear", wide.table()}};
}

TEST(StudyClaims, C7WideZonesRaiseEveryMetric) {
  // All three x1.5 ([1.43, 1.57] above 1): reproduced.
  json c = claim(study::evaluate_claims(wide_and_narrow(1.5, 1.5, 1.5)), "C7");
  EXPECT_EQ(c["verdict"], "reproduced") << c.dump();
  ASSERT_EQ(c["sub_results"].size(), 3u);
  EXPECT_NEAR(c["sub_results"][2]["value"].get<double>(), 1.5, 1e-12);
  // Energy x0.8 ([0.76, 0.84] wholly below 1): not reproduced, whatever the other two.
  c = claim(study::evaluate_claims(wide_and_narrow(1.5, 1.5, 0.8)), "C7");
  EXPECT_EQ(c["verdict"], "not reproduced");
  // Strength x1.0 (straddles 1), the others above: not resolved.
  c = claim(study::evaluate_claims(wide_and_narrow(1.0, 1.5, 1.5)), "C7");
  EXPECT_EQ(c["verdict"], "not resolved");
  // No wide part: not resolved, said once.
  c = claim(study::evaluate_claims({{"fig6", wide_and_narrow(1, 1, 1).at("fig6")}}), "C7");
  EXPECT_EQ(c["verdict"], "not resolved");
  EXPECT_TRUE(has_hint(c, "part wide_linear missing")) << c.dump();
}

TEST(StudyClaims, ModifiedLayerAgainstTheOriginalWithTheSameSeeds) {
  // fig6 at 1.0 has seeds 1..5 (strength 1.0 at seeds 1-3, 3.0 at 4-5); the modified point has
  // seeds 1..3 at 1.2: against the same seeds the ratio is 1.2 exactly (n = 3 both), not
  // 1.2 / 1.8. No range: "no claim in the paper".
  TableText original({kRatio});
  for (long s = 1; s <= 5; ++s) original.run({"1.0"}, s, {{kStrength, s <= 3 ? "1" : "3"}});
  TableText modified({"modified_layer.dissolved_fraction", "nano.content"});
  for (long s = 1; s <= 3; ++s) modified.run({"0.1", "0.3"}, s, {{kStrength, "1.2"}});
  const json c = claim(
      study::evaluate_claims({{"fig6", original.table()}, {"modified", modified.table()}}), "M");
  EXPECT_EQ(c["verdict"], "no claim in the paper");
  ASSERT_EQ(c["sub_results"].size(), 1u);
  const json& s = c["sub_results"][0][kStrength];
  EXPECT_NEAR(s["value"].get<double>(), 1.2, 1e-12);
  EXPECT_EQ(s["points"][1]["n"], 3);
  EXPECT_FALSE(s.contains("verdict"));
}

TEST(StudyClaims, ResolutionChangeFromTheCoarsestSize) {
  // Strength 1.0, 1.05, 1.1 at d = 0.6, 0.45, 0.3 (cv 0.02): the change from d = 0.6 is 0, 5 and
  // 10 %, rows coarsest first.
  TableText t({"mca.automaton_size_um"});
  t.three({"0.3"}, {{kStrength, 1.1}});
  t.three({"0.6"}, {{kStrength, 1.0}});
  t.three({"0.45"}, {{kStrength, 1.05}});
  const json r = study::evaluate_claims({{"resolution", t.table()}})["informational"]["resolution"];
  ASSERT_EQ(r["rows"].size(), 3u);
  EXPECT_DOUBLE_EQ(r["rows"][0]["automaton_size_um"].get<double>(), 0.6);
  EXPECT_NEAR(r["rows"][0][kStrength]["change_from_coarsest"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(r["rows"][2][kStrength]["change_from_coarsest"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(r["rows"][2][kStrength]["change_interval"][1].get<double>(),
              1.1 * std::exp(kH3) - 1.0, 1e-5);
}

TEST(StudyClaims, GradientAndSlopeClaimsAtEveryAutomatonSize) {
  // Part fig8_resolution: at d = 0.6 the wide zone's gradient is the larger (narrow/wide 0.7: C6
  // not reproduced, the whole interval below 2); at d = 0.3 it is 2.5x smaller (inside [2, 3]
  // with cv 0.02: reproduced). Hardening slope wide/narrow 1.35 at both (C8 reproduced).
  TableText t({"interface.kind", "mca.automaton_size_um"});
  const char* g = "gradient_path_max_median_MPa_per_um";
  const char* h = "hardening_slope_per_deg";
  t.three({"narrow", "0.6"}, {{g, 70.0}, {h, 0.1}});
  t.three({"wide", "0.6"}, {{g, 100.0}, {h, 0.135}});
  t.three({"narrow", "0.3"}, {{g, 250.0}, {h, 0.1}});
  t.three({"wide", "0.3"}, {{g, 100.0}, {h, 0.135}});
  const json doc = study::evaluate_claims({{"fig8_resolution", t.table()}});
  const json& r = doc["informational"]["fig8_resolution"];
  ASSERT_EQ(r["rows"].size(), 2u);
  EXPECT_DOUBLE_EQ(r["rows"][0]["automaton_size_um"].get<double>(), 0.6);  // coarsest first
  EXPECT_NEAR(r["rows"][0]["C6"]["value"].get<double>(), 0.7, 1e-12);
  EXPECT_EQ(r["rows"][0]["C6"]["verdict"], "not reproduced");
  EXPECT_NEAR(r["rows"][1]["C6"]["value"].get<double>(), 2.5, 1e-12);
  EXPECT_EQ(r["rows"][1]["C6"]["verdict"], "reproduced");
  EXPECT_EQ(r["rows"][1]["C8"]["verdict"], "reproduced");
  // The claims themselves stay on part fig8 (missing here).
  EXPECT_EQ(claim(doc, "C6")["verdict"], "not resolved");
  EXPECT_NE(study::claims_markdown(doc).find("| 0.3 | 2.5"), std::string::npos)
      << study::claims_markdown(doc);
}

TEST(StudyClaims, MissingPartsAreNotResolvedNeverACrash) {
  // No part at all: every claim not resolved (the modified layer keeps its own label), each hint
  // naming the missing part; the markdown still renders.
  const json doc = study::evaluate_claims({});
  ASSERT_EQ(doc["claims"].size(), 9u);
  for (const auto& c : doc["claims"]) {
    EXPECT_EQ(c["verdict"], c["id"] == "M" ? "no claim in the paper" : "not resolved") << c.dump();
    EXPECT_TRUE(has_hint(c, "missing")) << c.dump();
  }
  EXPECT_TRUE(has_hint(claim(doc, "C1"), "part fig6 missing"));
  EXPECT_TRUE(has_hint(claim(doc, "C6"), "part fig8 missing"));
  EXPECT_EQ(doc["missing_parts"].size(), 7u);
  const std::string md = study::claims_markdown(doc);
  EXPECT_NE(md.find("| C1 strength about x2"), std::string::npos) << md;
  EXPECT_NE(md.find("part resolution missing"), std::string::npos);
  // A part without the point: named.
  TableText t({kRatio});
  t.three({"0.5"}, {{kStrength, 0.6}});
  EXPECT_TRUE(has_hint(claim(study::evaluate_claims({{"fig6", t.table()}}), "C1"),
                       "no complete run at fig6 strength_ratio=2.5"));
}

}  // namespace

// Two sweeps point by point (compare_parts.hpp): the ratio changed/reference of three-seed samples
// at cv 0.02 has the log-delta interval ratio·exp(±kH3) (hand computation above, Welch dof 4). A
// doubled strength is a resolved rise, a 1 % change is not resolved, a point of one sweep only is
// left out, and a critical angle of unfailed specimens (a lower bound) cannot show a fall.
TEST(StudyCompare, RatiosOfTwoSweepsWithTheirIntervals) {
  TableText ref({kRatio}), chg({kRatio});
  ref.three({"0.5"}, {{kStrength, 0.6}, {kAngle, 1.0}}, {{"specimen_failed", "true"}});
  ref.three({"1.0"}, {{kStrength, 1.0}, {kAngle, 2.0}}, {{"specimen_failed", "true"}});
  ref.three({"2.5"}, {{kStrength, 1.2}, {kAngle, 3.0}}, {{"specimen_failed", "true"}});
  chg.three({"0.5"}, {{kStrength, 1.2}, {kAngle, 1.01}}, {{"specimen_failed", "true"}});
  // At 1.0 the changed sweep's specimens did not fail: its angles are final angles, lower bounds.
  for (long seed = 1; seed <= 3; ++seed) {
    const std::string f = TableText::num(1.0 + 0.02 * double(seed - 2));
    chg.run({"1.0"}, seed,
            {{kStrength, f}, {kAngle, ""}, {"specimen_failed", "false"}, {"final_angle_deg", f}});
  }
  const study::Parts parts = {{"coarse", ref.table()}, {"fine", chg.table()}};
  const json c = study::compare_parts(parts, "coarse", "fine", kRatio, {kStrength, kAngle});
  ASSERT_EQ(c["rows"].size(), 4u);  // 0.5 and 1.0, two metrics each; 2.5 is not in "fine"
  const auto row = [&](double value, const std::string& metric) {
    for (const auto& r : c["rows"])
      if (r["value"] == value && r["metric"] == metric) return r;
    return json();
  };
  const json doubled = row(0.5, kStrength);
  EXPECT_NEAR(doubled["ratio"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(doubled["ratio_ci95"][0].get<double>(), 2.0 * std::exp(-kH3), 1e-5);
  EXPECT_NEAR(doubled["ratio_ci95"][1].get<double>(), 2.0 * std::exp(kH3), 1e-5);
  EXPECT_EQ(doubled["change"], "higher");
  const json small = row(0.5, kAngle);
  EXPECT_NEAR(small["ratio"].get<double>(), 1.01, 1e-12);
  // The ratio of the means does not resolve it (1.01·exp(−kH3) = 0.966 < 1), but every seed rose
  // by exactly 1 %: the paired ratio has zero spread and decides a resolved rise.
  EXPECT_LT(small["ratio_ci95"][0].get<double>(), 1.0);
  EXPECT_EQ(small["judged_by"], "paired");
  EXPECT_NEAR(small["paired_ratio_ci95"][0].get<double>(), 1.01, 1e-12);
  EXPECT_EQ(small["change"], "higher");
  // Lower bounds of 1.0 against 2.0: the fall to 0.5 is not resolved (the true ratio may be 1).
  const json bounded = row(1.0, kAngle);
  EXPECT_EQ(bounded["bound"], "lower");
  EXPECT_EQ(bounded["change"], "not resolved");
  EXPECT_EQ(bounded["judged_by"], "unpaired");  // a point with lower bounds is not paired
  EXPECT_TRUE(bounded["paired_ratio"].is_null());
  EXPECT_NE(study::comparison_markdown(c).find("| 0.5 | strength_normalized |"), std::string::npos);
}

// The paired ratio (statistics.hpp, paired_ratio) against a hand computation: structures whose
// strengths spread by ±20 % and rise by 4–6 % each. The ratio of the means, 1.05, has a log-delta
// interval that straddles 1 (the structures' spread); the paired one is the t interval (2 dof,
// t_{0.975,2} = 4.302653) of the three logs ln(1.05), ln(1.25/1.2), ln(0.85/0.8), exponentiated,
// and resolves the rise. A seed run by one sweep only is not paired (two common seeds, 1 dof,
// t_{0.975,1} = 12.7062), and a share of zero gives no paired ratio.
TEST(StudyCompare, PairedRatioOverCommonSeedsDecidesTheChange) {
  TableText ref({kRatio}), chg({kRatio});
  const double r[3] = {1.0, 1.2, 0.8}, c[3] = {1.05, 1.25, 0.85};
  for (long seed = 1; seed <= 3; ++seed) {
    ref.run({"1.0"}, seed, {{kStrength, TableText::num(r[seed - 1])}, {"interface_share", "0"}});
    chg.run(
        {"1.0"}, seed,
        {{kStrength, TableText::num(c[seed - 1])}, {"interface_share", seed == 3 ? "0.3" : "0"}});
    if (seed < 3) {  // point 2.0: seed 3 only in the reference
      ref.run({"2.0"}, seed, {{kStrength, TableText::num(r[seed - 1])}});
      chg.run({"2.0"}, seed, {{kStrength, TableText::num(c[seed - 1])}});
    }
  }
  ref.run({"2.0"}, 3, {{kStrength, TableText::num(r[2])}});
  const study::Parts parts = {{"a", ref.table()}, {"b", chg.table()}};
  const json cmp = study::compare_parts(parts, "a", "b", kRatio, {kStrength, "interface_share"});
  const auto row = [&](double value, const std::string& metric) {
    for (const auto& x : cmp["rows"])
      if (x["value"] == value && x["metric"] == metric) return x;
    return json();
  };
  const double l[3] = {std::log(1.05), std::log(1.25 / 1.2), std::log(0.85 / 0.8)};
  const double m = (l[0] + l[1] + l[2]) / 3.0;
  const double sd = std::sqrt(
      ((l[0] - m) * (l[0] - m) + (l[1] - m) * (l[1] - m) + (l[2] - m) * (l[2] - m)) / 2.0);
  const double h = 4.302653 * sd / std::sqrt(3.0);
  const json s = row(1.0, kStrength);
  EXPECT_NEAR(s["ratio"].get<double>(), 1.05, 1e-12);
  EXPECT_LT(s["ratio_ci95"][0].get<double>(), 1.0);  // cv 0.2 at 3 seeds: unpaired straddles 1
  EXPECT_EQ(s["paired_seeds"], 3);
  EXPECT_NEAR(s["paired_ratio"].get<double>(), std::exp(m), 1e-12);
  EXPECT_NEAR(s["paired_ratio_ci95"][0].get<double>(), std::exp(m - h), 1e-6);
  EXPECT_NEAR(s["paired_ratio_ci95"][1].get<double>(), std::exp(m + h), 1e-6);
  EXPECT_GT(s["paired_ratio_ci95"][0].get<double>(), 1.0);
  EXPECT_EQ(s["change"], "higher");
  EXPECT_EQ(s["judged_by"], "paired");
  const json two = row(2.0, kStrength);
  const double m2 = 0.5 * (l[0] + l[1]), sd2 = std::abs(l[0] - l[1]) / std::sqrt(2.0);
  EXPECT_EQ(two["paired_seeds"], 2);
  EXPECT_NEAR(two["paired_ratio_ci95"][0].get<double>(),
              std::exp(m2 - 12.7062 * sd2 / std::sqrt(2.0)), 1e-4);
  const json share = row(1.0, "interface_share");
  EXPECT_TRUE(share["paired_ratio"].is_null());  // zero in the reference: no log ratio
  EXPECT_EQ(share["judged_by"], "unpaired");
  // Shares 0, 0, 0.3: mean 0.1, s = 0.1732, t interval 0.1 -+ 4.302653 s / sqrt(3) = [-0.33, 0.53],
  // shown clipped to the share's support [0, 1].
  EXPECT_EQ(share["changed_text"].get<std::string>(), "0.1 [0, 0.53] (3)");
  EXPECT_NE(study::comparison_markdown(cmp).find("(paired)"), std::string::npos);
}
