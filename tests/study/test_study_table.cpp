// Study tables on synthetic records: CSV cells, per-run rows, statistics over seeds, the paper's
// checks; and the reuse rules (fingerprints without origins, complete summaries only).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "study/execute.hpp"
#include "study/table.hpp"

namespace {

using namespace cermet;
using nlohmann::json;
namespace fs = std::filesystem;

/// A record as execute_plan() makes it, with the given results.
json record(std::size_t index, std::vector<std::string> values, long seed, json results,
            const std::string& status = "complete") {
  return {{"index", index},
          {"run_dir", "runs/" + std::to_string(index)},
          {"values", values},
          {"seed", seed},
          {"status", status},
          {"reused", false},
          {"summary",
           {{"results", results},
            {"wall_time_s", 1.5},
            {"model", {{"automata", 100}}},
            {"steps", 10}}}};
}

json results(double strength, json angle, double energy, double share, bool failed = true) {
  return {{"strength_normalized", strength},
          {"critical_angle_deg", angle},
          {"fracture_energy_normalized_deg", energy},
          {"interface_share", share},
          {"failed", failed},
          {"final_angle_deg", 12.0},
          {"fracture_mode", share >= 0.5 ? "interfacial" : "matrix"},
          {"broken_bonds_at_failure",
           {{"binder", 3}, {"tic", 0}, {"interface", 5}, {"transition", 0}}}};
}

TEST(StudyTable, CsvCells) {
  EXPECT_EQ(study::csv_cell(nullptr), "");
  EXPECT_EQ(study::csv_cell(0.1), "0.1");
  EXPECT_EQ(study::csv_cell(1.0 / 3.0), "0.333333333333");
  EXPECT_EQ(study::csv_cell(42), "42");
  EXPECT_EQ(study::csv_cell(true), "true");
  EXPECT_EQ(study::csv_cell(NAN), "");
  EXPECT_EQ(study::csv_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(study::csv_cell("say \"x\", then"), "\"say \"\"x\"\", then\"");
}

TEST(StudyTable, OneRowPerRunWithTheSummarysValues) {
  const std::vector<study::Axis> axes = {{"interface.strength_ratio", {"0.5", "2.5"}}};
  const std::vector<json> recs = {record(0, {"0.5"}, 1, results(0.5, 1.25, 2.0, 0.8)),
                                  record(1, {"2.5"}, 1, results(1.0, nullptr, 20.0, 0.1))};
  const std::string csv = study::sweep_csv(axes, recs);
  std::istringstream in(csv);
  std::string header, row0, row1, extra;
  std::getline(in, header), std::getline(in, row0), std::getline(in, row1);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header.rfind("index,interface.strength_ratio,seed,status,strength_normalized,", 0), 0u);
  EXPECT_NE(header.find(",broken_interface,"), std::string::npos);
  EXPECT_EQ(row0.rfind("0,0.5,1,complete,0.5,", 0), 0u) << row0;
  // The missing critical angle is an empty cell, the broken bonds by type are read from the map.
  EXPECT_EQ(row1.rfind("1,2.5,1,complete,1,,", 0), 0u) << row1;
  EXPECT_NE(row0.find(",3,0,5,0,"), std::string::npos) << row0;
  EXPECT_NE(row0.find(",1.5,runs/0"), std::string::npos) << row0;
}

TEST(StudyTable, StatisticsSkipMissingValues) {
  const json s = study::statistics({1.0, 2.0, NAN, 3.0});
  EXPECT_DOUBLE_EQ(s["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["std"].get<double>(), 1.0);  // sample standard deviation
  EXPECT_DOUBLE_EQ(s["min"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["max"].get<double>(), 3.0);
  EXPECT_EQ(s["n"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(study::statistics({4.0})["std"].get<double>(), 0.0);
  EXPECT_EQ(study::statistics({NAN})["n"].get<int>(), 0);
}

/// One cell of a sweep_stats.csv row by column name (the cells here hold no quoted commas).
std::string stats_cell(const std::string& csv, std::size_t row, const std::string& column) {
  std::istringstream in(csv);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    lines.push_back(cells);
  }
  const auto& head = lines.at(0);
  const auto col = std::find(head.begin(), head.end(), column);
  if (col == head.end()) ADD_FAILURE() << "no column " << column;
  const std::size_t i = std::size_t(col - head.begin());
  const auto& cells = lines.at(row + 1);
  return i < cells.size() ? cells[i] : std::string("<missing>");
}

TEST(StudyTable, StatisticsCarryTheStudentTIntervalOfTheMean) {
  // Values 1..5: mean 3, s = sqrt(2.5), t_{0.975,4} = 2.776445 (t table) -> half-width
  // 2.776445 sqrt(2.5)/sqrt(5) = 1.96324. Tolerance 1e-5: the hand value is rounded to 5 decimals.
  const json s = study::statistics({1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_NEAR(s["ci95_half"].get<double>(), 1.96324, 1e-5);
  EXPECT_NEAR(s["ci95_low"].get<double>(), 3.0 - 1.96324, 1e-5);
  EXPECT_NEAR(s["ci95_high"].get<double>(), 3.0 + 1.96324, 1e-5);
  // One value (and none) gives no interval: null, not a zero-width interval.
  for (const json& t : {study::statistics({4.0}), study::statistics({NAN})})
    for (const char* k : {"ci95_low", "ci95_high", "ci95_half"})
      EXPECT_TRUE(t.at(k).is_null()) << k << " " << t.dump();
}

TEST(StudyTable, StatsCsvCarriesTheIntervalsAfterEachMetricsCount) {
  const std::vector<study::Axis> axes = {{"interface.strength_ratio", {"0.5", "1.0", "2.5"}}};
  std::vector<json> recs;
  std::size_t index = 0;
  // Point 0.5: five seeds, strengths 1..5 (half-width 1.96324, t_{0.975,4} = 2.776445).
  for (long seed = 1; seed <= 5; ++seed)
    recs.push_back(
        record(index++, {"0.5"}, seed, results(double(seed), 2.0 * double(seed), 3.0, 0.9)));
  // Point 1.0: five seeds, two failed — the first of them with a strength of 100 in its summary,
  // which must not count. n = 3, strengths 1, 2, 3: mean 2, s = 1, half-width
  // t_{0.975,2}/sqrt(3) = 4.302653/sqrt(3) = 2.48414.
  for (long seed = 1; seed <= 3; ++seed)
    recs.push_back(record(index++, {"1.0"}, seed, results(double(seed), 1.0, 3.0, 0.9)));
  recs.push_back(record(index++, {"1.0"}, 4, results(100.0, 1.0, 3.0, 0.9), "failed"));
  recs.push_back(record(index++, {"1.0"}, 5, json::object(), "failed"));
  // Point 2.5: one complete seed with no critical angle, four failed: no interval, empty cells.
  recs.push_back(record(index++, {"2.5"}, 1, results(1.5, nullptr, 3.0, 0.1)));
  for (long seed = 2; seed <= 5; ++seed)
    recs.push_back(record(index++, {"2.5"}, seed, json::object(), "failed"));
  const json st = study::point_statistics(axes, 5, recs);
  ASSERT_EQ(st.size(), 3u);
  const std::string csv = study::stats_csv(axes, st);

  // Each metric's group: the original five columns, then the three interval columns.
  EXPECT_NE(csv.find("strength_normalized_mean,strength_normalized_std,strength_normalized_min,"
                     "strength_normalized_max,strength_normalized_n,strength_normalized_ci95_low,"
                     "strength_normalized_ci95_high,strength_normalized_ci95_half,"
                     "critical_angle_deg_mean,"),
            std::string::npos)
      << csv.substr(0, csv.find('\n'));
  const auto num = [&](std::size_t row, const std::string& col) {
    const std::string c = stats_cell(csv, row, col);
    return c.empty() ? NAN : std::stod(c);
  };
  // Tolerance 1e-5: the hand values are rounded to 5 decimals (the CSV keeps 12 digits).
  EXPECT_NEAR(num(0, "strength_normalized_ci95_half"), 1.96324, 1e-5);
  EXPECT_NEAR(num(0, "strength_normalized_ci95_low"), 3.0 - 1.96324, 1e-5);
  EXPECT_NEAR(num(0, "strength_normalized_ci95_high"), 3.0 + 1.96324, 1e-5);
  EXPECT_NEAR(num(0, "critical_angle_deg_ci95_half"), 2.0 * 1.96324, 2e-5);  // twice the values
  // Identical values: a zero-width interval, defined (n = 5).
  EXPECT_EQ(stats_cell(csv, 0, "fracture_energy_normalized_deg_ci95_half"), "0");

  EXPECT_EQ(stats_cell(csv, 1, "failed_runs"), "2");
  EXPECT_EQ(stats_cell(csv, 1, "strength_normalized_n"), "3");
  EXPECT_NEAR(num(1, "strength_normalized_mean"), 2.0, 1e-12);
  EXPECT_NEAR(num(1, "strength_normalized_ci95_half"), 2.48414, 1e-5);
  EXPECT_NEAR(st[1]["metrics"]["strength_normalized"]["ci95_high"].get<double>(), 2.0 + 2.48414,
              1e-5);

  EXPECT_EQ(stats_cell(csv, 2, "strength_normalized_n"), "1");
  for (const char* c :
       {"strength_normalized_ci95_low", "strength_normalized_ci95_high",
        "strength_normalized_ci95_half", "critical_angle_deg_mean", "critical_angle_deg_ci95_half"})
    EXPECT_EQ(stats_cell(csv, 2, c), "") << c;
  EXPECT_EQ(stats_cell(csv, 2, "critical_angle_deg_n"), "0");
  EXPECT_TRUE(st[2]["metrics"]["strength_normalized"]["ci95_half"].is_null());
}

TEST(StudyTable, PointsGroupTheirSeedsAndLeaveFailedRunsOut) {
  const std::vector<study::Axis> axes = {{"interface.kind", {"narrow", "wide"}}};
  const std::vector<json> recs = {
      record(0, {"narrow"}, 1, results(1.0, 2.0, 3.0, 0.9)),
      record(1, {"narrow"}, 2, results(1.2, 4.0, 5.0, 0.7)),
      record(2, {"wide"}, 1, results(1.5, 5.0, 8.0, 0.2)),
      record(3, {"wide"}, 2, json::object(), "failed"),
  };
  const json st = study::point_statistics(axes, 2, recs);
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0]["values"]["interface.kind"], "narrow");
  EXPECT_NEAR(st[0]["metrics"]["strength_normalized"]["mean"].get<double>(), 1.1, 1e-12);
  EXPECT_NEAR(st[0]["metrics"]["strength_normalized"]["std"].get<double>(), std::sqrt(0.02), 1e-12);
  EXPECT_EQ(st[0]["fracture_modes"]["interfacial"], 2);
  EXPECT_EQ(st[1]["failed_runs"], 1);
  EXPECT_EQ(st[1]["metrics"]["strength_normalized"]["n"], 1);
  EXPECT_DOUBLE_EQ(st[1]["metrics"]["specimen_failed"]["mean"].get<double>(), 1.0);
  const std::string csv = study::stats_csv(axes, st);
  EXPECT_EQ(csv.rfind("interface.kind,runs,failed_runs,strength_normalized_mean,", 0), 0u);
  // wide: one complete run — mean 1.5, std 0, min = max = 1.5, n = 1, and no interval.
  EXPECT_NE(csv.find("\nwide,2,1,1.5,0,1.5,1.5,1,,,,"), std::string::npos) << csv;
}

/// Three seeds of a point: `r` with every number scaled by 0.98, 1 and 1.02 (mean unchanged,
/// coefficient of variation 0.02 in every metric).
std::vector<json> three_seeds(std::size_t& index, const std::string& value, double strength,
                              double angle, double energy, double share) {
  std::vector<json> out;
  for (long seed = 1; seed <= 3; ++seed) {
    const double f = 1.0 + 0.02 * double(seed - 2);
    out.push_back(
        record(index++, {value}, seed, results(strength * f, angle * f, energy * f, share * f)));
  }
  return out;
}

TEST(StudyTable, PaperChecksOnTheInterfaceStrengthSweep) {
  const std::vector<study::Axis> axes = {
      {"interface.strength_ratio", {"0.5", "0.7", "1.0", "2.5"}}};
  // Strength x2, energy x10, angle x8; interfacial at 0.5 and 0.7, matrix at 2.5 (share 0.05);
  // steepest near 1. Three seeds at cv 0.02: the ratio intervals are ratio x exp(-+0.045)
  // (t_{0.975,4} sqrt(2 0.02^2 / 3)), e.g. strength [1.91, 2.09], inside every range, and the
  // share intervals are +-0.05 x the mean (t_{0.975,2} 0.02 / sqrt 3): every check reproduced.
  std::vector<json> recs;
  std::size_t i = 0;
  for (const auto& v :
       {three_seeds(i, "0.5", 0.6, 0.5, 1.0, 0.9), three_seeds(i, "0.7", 0.65, 0.6, 1.2, 0.8),
        three_seeds(i, "1.0", 1.0, 3.0, 6.0, 0.4), three_seeds(i, "2.5", 1.2, 4.0, 10.0, 0.05)})
    recs.insert(recs.end(), v.begin(), v.end());
  const json checks = study::paper_checks(axes, recs);
  // 3 ratios, 3 rises, 3 steepest intervals, the mode change and the share at 2.5.
  ASSERT_EQ(checks.size(), 11u) << checks.dump(1);
  for (const auto& c : checks) {
    EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
    EXPECT_EQ(c["verdict"], "reproduced") << c.dump();
  }
  EXPECT_EQ(checks[0]["check"], "strength(2.5)/(0.5)");
  EXPECT_NEAR(checks[0]["value"].get<double>(), 2.0, 1e-12);  // mean 1.2 / mean 0.6
  EXPECT_NEAR(checks[0]["interval"][0].get<double>(), 2.0 * std::exp(-0.0453391), 1e-5);

  // A strength that falls by more than the 5 % allowance breaks the rise.
  std::vector<json> bad;
  i = 0;
  for (const auto& v :
       {three_seeds(i, "0.5", 0.6, 0.5, 1.0, 0.9), three_seeds(i, "0.7", 0.5, 0.6, 1.2, 0.8),
        three_seeds(i, "1.0", 1.0, 3.0, 6.0, 0.4), three_seeds(i, "2.5", 1.2, 4.0, 10.0, 0.05)})
    bad.insert(bad.end(), v.begin(), v.end());
  bool rise_missed = false;
  for (const auto& c : study::paper_checks(axes, bad))
    if (c["check"] == "strength_normalized rises with the ratio")
      rise_missed = !c["passed"].get<bool>() && c["verdict"] == "not reproduced";
  EXPECT_TRUE(rise_missed);
}

TEST(StudyTable, PaperChecksOfOneSeedAreNotResolved) {
  // One seed per point gives no interval (statistics.md §1): the strength ratio's value is still
  // the ratio of the two runs, 1.2 / 0.6 = 2, but its verdict is "not resolved", not a pass.
  const std::vector<study::Axis> axes = {{"interface.strength_ratio", {"0.5", "2.5"}}};
  const std::vector<json> recs = {record(0, {"0.5"}, 1, results(0.6, 0.5, 1.0, 0.9)),
                                  record(1, {"2.5"}, 1, results(1.2, 4.0, 10.0, 0.05))};
  const json checks = study::paper_checks(axes, recs);
  ASSERT_EQ(checks[0]["check"], "strength(2.5)/(0.5)");
  EXPECT_NEAR(checks[0]["value"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(checks[0]["verdict"], "not resolved");
  EXPECT_FALSE(checks[0]["passed"].get<bool>());
  EXPECT_NE(checks[0]["note"].get<std::string>().find("n = 1"), std::string::npos);
}

TEST(StudyTable, AnUnreachedCriticalAngleIsALowerBound) {
  const std::vector<study::Axis> axes = {{"interface.strength_ratio", {"0.5", "2.5"}}};
  const std::vector<json> recs = {record(0, {"0.5"}, 1, results(0.6, 1.0, 1.0, 0.9)),
                                  record(1, {"2.5"}, 1, results(1.2, nullptr, 10.0, 0.1, false))};
  int seen = 0;
  for (const auto& c : study::paper_checks(axes, recs)) {
    if (c["check"] == "critical angle(2.5)/(0.5)") {
      EXPECT_DOUBLE_EQ(c["value"].get<double>(), 12.0);  // final angle / angle at 0.5
      EXPECT_EQ(c["bound"], "lower");
      EXPECT_NE(c["note"].get<std::string>().find("had not failed"), std::string::npos);
      ++seen;
    }
    if (c["check"] == "fracture energy(2.5)/(0.5)") {
      EXPECT_EQ(c["bound"], "lower");  // integrated only up to the angle limit
      ++seen;
    }
  }
  EXPECT_EQ(seen, 2);
}

TEST(StudyTable, KindChecksJudgeTheWideZoneClaims) {
  // Narrow vs wide, three seeds each at cv 0.02 (ratio intervals ratio x exp(-+0.045)): energy,
  // strength and angle x1.5 (above 1: reproduced), hardening slope x1.35 ([1.29, 1.41] inside
  // [1.25, 1.45]) and gradient narrow/wide 2.5 ([2.39, 2.62] inside [2, 3]).
  const std::vector<study::Axis> axes = {{"interface.kind", {"narrow", "wide"}}};
  std::vector<json> recs;
  std::size_t index = 0;
  for (const char* kind : {"narrow", "wide"})
    for (long seed = 1; seed <= 3; ++seed) {
      const double f = 1.0 + 0.02 * double(seed - 2), w = kind[0] == 'w' ? 1.5 : 1.0;
      json r = results(w * f, 2.0 * w * f, 3.0 * w * f, 0.5);
      r["hardening_slope_per_deg"] = (kind[0] == 'w' ? 1.35 : 1.0) * 0.2 * f;
      r["comparison_state"] = {
          {"broken_bonds", 0},
          {"interface_gradient",
           {{"path_max_MPa_per_um", {{"median", (kind[0] == 'w' ? 100.0 : 250.0) * f}}}}}};
      recs.push_back(record(index++, {kind}, seed, r));
    }
  const json checks = study::paper_checks(axes, recs);
  ASSERT_EQ(checks.size(), 5u);
  EXPECT_EQ(checks[0]["check"], "fracture energy wide/narrow");
  for (const auto& c : checks) EXPECT_EQ(c["verdict"], "reproduced") << c.dump();
  EXPECT_NEAR(checks[1]["value"].get<double>(), 1.35, 1e-12);
  EXPECT_NEAR(checks[2]["value"].get<double>(), 2.5, 1e-12);
  EXPECT_EQ(checks[2]["claim"], "C6");
}

TEST(StudyReuse, FingerprintsIgnoreWhereValuesCameFrom) {
  const json a = {
      {"mca", {{"automaton_size_um", {{"value", 0.6}, {"unit", "um"}, {"origin", "a.ini:3"}}}}}};
  json b = a;
  b["mca"]["automaton_size_um"]["origin"] = "--set";
  EXPECT_EQ(study::inputs_fingerprint(a), study::inputs_fingerprint(b));
  b["mca"]["automaton_size_um"]["value"] = 0.3;
  EXPECT_NE(study::inputs_fingerprint(a), study::inputs_fingerprint(b));
}

TEST(StudyReuse, OnlyACompleteSummaryWithTheSameInputsIsReused) {
  const fs::path dir = fs::temp_directory_path() / "cermet_study_reuse_unit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const json inputs = {{"interface", {{"strength_ratio", {{"value", 0.5}, {"origin", "x"}}}}}};
  const std::string fp = study::inputs_fingerprint(inputs);
  EXPECT_TRUE(study::reusable_summary(dir, fp).is_null());  // nothing there
  const auto write = [&](const json& s) { std::ofstream(dir / "summary.json") << s.dump(); };
  write({{"status", "complete"}, {"inputs", inputs}, {"results", {{"strength_normalized", 1}}}});
  EXPECT_FALSE(study::reusable_summary(dir, fp).is_null());
  write({{"status", "running"}, {"inputs", inputs}, {"results", json::object()}});
  EXPECT_TRUE(study::reusable_summary(dir, fp).is_null());
  write({{"status", "complete"}, {"inputs", inputs}, {"results", json::object()}});
  EXPECT_TRUE(study::reusable_summary(dir, study::inputs_fingerprint(json::object())).is_null());
  // Asked for one version, a run of another is not reused.
  write({{"status", "complete"},
         {"version", "0.1.0+aaaa"},
         {"inputs", inputs},
         {"results", {{"x", 1}}}});
  EXPECT_FALSE(study::reusable_summary(dir, fp, "0.1.0+aaaa").is_null());
  EXPECT_TRUE(study::reusable_summary(dir, fp, "0.1.0+bbbb").is_null());
  EXPECT_FALSE(study::reusable_summary(dir, fp).is_null());
  std::ofstream(dir / "summary.json") << "{ truncated";
  EXPECT_TRUE(study::reusable_summary(dir, fp).is_null());
  fs::remove_all(dir);
}

TEST(StudyReuse, RoundRobinAndExitCodes) {
  EXPECT_EQ(study::owner_rank(0, 2), 0);
  EXPECT_EQ(study::owner_rank(5, 2), 1);
  EXPECT_EQ(study::owner_rank(5, 1), 0);
  json ok = {{"status", "complete"}};
  json numerical = {{"status", "failed"}, {"error_kind", "numerical"}};
  json input = {{"status", "failed"}, {"error_kind", "input"}};
  EXPECT_EQ(study::exit_code_of({ok, ok}), 0);
  EXPECT_EQ(study::exit_code_of({ok, numerical}), 3);
  EXPECT_EQ(study::exit_code_of({numerical, input}), 2);
}

}  // namespace
