// cermet-study end to end on the tiny scene (a run takes 1-3 s; --no-snapshots leaves out the
// HDF5 snapshots and the pictures drawn with them, which cost more than the run): the sweep's
// tables hold the runs' own numbers, complete runs are reused (and said so), string values work,
// bad input ends with exit 2 and nothing written, and the convergence study names its cheapest
// setting.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "study_cli_support.hpp"

namespace fs = std::filesystem;
using namespace cermet::test_cli;
using namespace cermet::test_study;
using nlohmann::json;

namespace {

const fs::path kBin = fs::path(CERMET_BIN_DIR) / "cermet-study";
const std::string kTiny = (fs::path(CERMET_TEST_DATA_DIR) / "scenes" / "study_tiny.ini").string();

json read_json(const fs::path& f) { return json::parse(read_file(f)); }

/// A CSV cell against a summary value: empty for null, else equal to 1e-11 relative (12 digits).
void expect_cell_matches(const std::string& cell, const json& value, const std::string& what) {
  if (value.is_null()) {
    EXPECT_EQ(cell, "") << what;
  } else if (value.is_boolean()) {
    EXPECT_EQ(cell, value.get<bool>() ? "true" : "false") << what;
  } else if (value.is_string()) {
    EXPECT_EQ(cell, value.get<std::string>()) << what;
  } else {
    const double v = value.get<double>();
    ASSERT_FALSE(cell.empty()) << what;
    EXPECT_NEAR(std::stod(cell), v, 1e-11 * std::max(1.0, std::abs(v))) << what;
  }
}

TEST(StudySweepCli, WritesOneRowPerRunEqualToTheRunsSummaries) {
  const fs::path out = scratch("study_sweep");
  const auto r = run(kBin,
                     "sweep --no-snapshots --scene " + kTiny +
                         " --vary interface.strength_ratio=0.5,1.0 --seeds 1 --out " + out.string(),
                     "study_sweep");
  ASSERT_EQ(r.exit_code, 0) << joined(r.stderr_lines);
  const Csv csv = read_csv(out / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "interface.strength_ratio"), "0.5");
  EXPECT_EQ(csv.at(1, "interface.strength_ratio"), "1.0");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(csv.at(i, "seed"), "1");
    EXPECT_EQ(csv.at(i, "status"), "complete");
    const json s = read_json(out / csv.at(i, "run_dir") / "summary.json");
    const json& res = s["results"];
    EXPECT_EQ(s["inputs"]["interface"]["strength_ratio"]["value"].get<double>(),
              std::stod(csv.at(i, "interface.strength_ratio")));
    for (const char* k : {"strength_normalized", "critical_angle_deg",
                          "fracture_energy_normalized_deg", "interface_share", "fracture_mode",
                          "initial_slope_per_deg", "hardening_slope_per_deg", "failure_angle_deg"})
      expect_cell_matches(csv.at(i, k), res[k], k);
    for (const char* t : {"binder", "tic", "interface", "transition"})
      expect_cell_matches(csv.at(i, std::string("broken_") + t), res["broken_bonds_at_failure"][t],
                          t);
    expect_cell_matches(csv.at(i, "specimen_failed"), res["failed"], "failed");
    expect_cell_matches(csv.at(i, "steps"), s["steps"], "steps");
    expect_cell_matches(csv.at(i, "wall_time_s"), s["wall_time_s"], "wall time");
  }
  // One seed per point: the mean is the run's value and the spread is zero.
  const Csv stats = read_csv(out / "sweep_stats.csv");
  ASSERT_EQ(stats.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(stats.at(i, "strength_normalized_mean"), csv.at(i, "strength_normalized"));
    EXPECT_EQ(stats.at(i, "strength_normalized_std"), "0");
    EXPECT_EQ(stats.at(i, "strength_normalized_n"), "1");
    // One seed gives no interval of the mean (docs/theory/statistics.md §1): empty, not zero.
    for (const char* c : {"strength_normalized_ci95_low", "strength_normalized_ci95_high",
                          "strength_normalized_ci95_half"})
      EXPECT_EQ(stats.at(i, c), "") << c;
  }
  const json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["command"], "sweep");
  ASSERT_EQ(summary["runs"].size(), 2u);
  EXPECT_EQ(summary["table"].size(), 2u);
  EXPECT_TRUE(summary["table"][0]["metrics"]["strength_normalized"]["ci95_half"].is_null());
  EXPECT_TRUE(summary.contains("paper_checks"));
  if (summary["plots"]["made"].get<bool>()) {
    for (const char* f : {"fig6a.png", "fig6a.svg", "fig6b.png", "fig6b.svg"})
      EXPECT_TRUE(fs::exists(out / f)) << f;
  } else {
    EXPECT_FALSE(summary["plots"]["note"].get<std::string>().empty());  // says why not
  }
}

TEST(StudySweepCli, ReusesCompleteRunsWithTheSameInputsAndSaysSo) {
  const fs::path out = scratch("study_reuse");
  const std::string base = kBin.string() + " sweep --no-plots --no-snapshots --scene " + kTiny +
                           " --out " + out.string();
  ASSERT_EQ(run_command(base + " --quiet --vary interface.strength_ratio=0.5", "reuse1").exit_code,
            0);
  const fs::path first = out / "runs" / "000_strength_ratio-0.5_s1";
  const std::string first_summary = read_file(first / "summary.json");

  // The plan grows in front: ratio 0.5 is now run 1, found in run 0's old folder and moved.
  const auto grown = run_command(base + " --vary interface.strength_ratio=0.7,0.5", "reuse2");
  ASSERT_EQ(grown.exit_code, 0) << joined(grown.stderr_lines);
  const std::string said = joined(grown.stderr_lines);
  EXPECT_NE(said.find("reusing"), std::string::npos) << said;
  EXPECT_NE(said.find("runs/001_strength_ratio-0.5_s1"), std::string::npos) << said;
  const fs::path moved = out / "runs" / "001_strength_ratio-0.5_s1";
  EXPECT_EQ(read_file(moved / "summary.json"), first_summary);  // not rerun
  json s = read_json(out / "summary.json");
  EXPECT_FALSE(s["runs"][0]["reused"].get<bool>());
  EXPECT_TRUE(s["runs"][1]["reused"].get<bool>());

  // A run without its summary (interrupted) is run again; the complete one is reused.
  fs::remove(out / "runs" / "000_strength_ratio-0.7_s1" / "summary.json");
  const auto again = run_command(base + " --vary interface.strength_ratio=0.7,0.5", "reuse3");
  ASSERT_EQ(again.exit_code, 0);
  EXPECT_NE(joined(again.stderr_lines).find("[2/2] runs/001_strength_ratio-0.5_s1 reused"),
            std::string::npos)
      << joined(again.stderr_lines);
  s = read_json(out / "summary.json");
  EXPECT_FALSE(s["runs"][0]["reused"].get<bool>());
  EXPECT_TRUE(s["runs"][1]["reused"].get<bool>());
  EXPECT_EQ(s["time"]["runs_computed"], 1);
  EXPECT_TRUE(fs::exists(out / "runs" / "000_strength_ratio-0.7_s1" / "summary.json"));

  // Changed inputs (another --set) are not reused.
  const auto changed = run_command(
      base + " --quiet --vary interface.strength_ratio=0.5 --set bending.max_angle_deg=3",
      "reuse4");
  ASSERT_EQ(changed.exit_code, 0);
  EXPECT_FALSE(read_json(out / "summary.json")["runs"][0]["reused"].get<bool>());
}

TEST(StudySweepCli, AStoppedStudyResumesItsRunFromTheCheckpoint) {
  // checkpoint.stop_at_step stops the first run as a SIGTERM would: exit 75, its checkpoint in
  // its folder. The same sweep again (without the key, which is no input of the results) resumes
  // that run and runs the other: the tables equal an uninterrupted study's but the wall times.
  const std::string sweep = kBin.string() + " sweep --quiet --no-plots --scene " + kTiny +
                            " --vary interface.strength_ratio=0.5,1.0 --out ";
  const fs::path ref = scratch("study_resume_ref"), out = scratch("study_resume");
  ASSERT_EQ(run_command(sweep + ref.string(), "resume_ref").exit_code, 0);
  const auto stopped =
      run_command(sweep + out.string() + " --set checkpoint.stop_at_step=1500", "resume_stop");
  EXPECT_EQ(stopped.exit_code, 75) << joined(stopped.stderr_lines);
  EXPECT_NE(joined(stopped.stderr_lines).find("rerun the same command to resume"),
            std::string::npos)
      << joined(stopped.stderr_lines);
  const fs::path first = out / "runs" / "000_strength_ratio-0.5_s1";
  EXPECT_TRUE(fs::exists(first / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(first / "summary.json"));
  const auto resumed = run_command(sweep + out.string(), "resume_again");
  ASSERT_EQ(resumed.exit_code, 0) << joined(resumed.stderr_lines);
  EXPECT_FALSE(fs::exists(first / "checkpoint.h5"));  // complete: removed
  for (const char* table : {"sweep.csv", "sweep_stats.csv"})
    EXPECT_EQ(without_columns(ref / table, "wall_time_s"),
              without_columns(out / table, "wall_time_s"))
        << table;
  for (const char* run : {"000_strength_ratio-0.5_s1", "001_strength_ratio-1.0_s1"})
    for (const char* file : {"series.csv", "breaks.csv"})
      EXPECT_EQ(read_file(ref / "runs" / run / file), read_file(out / "runs" / run / file))
          << run << "/" << file;
}

TEST(StudySweepCli, WideAndNarrowInterfacesAsStringValues) {
  const fs::path out = scratch("study_kind");
  const auto r =
      run(kBin,
          "sweep --no-plots --no-snapshots --scene " + kTiny +
              " --set interface.strength_ratio=0.7 --vary interface.kind=narrow,wide --out " +
              out.string(),
          "study_kind");
  ASSERT_EQ(r.exit_code, 0) << joined(r.stderr_lines);
  const Csv csv = read_csv(out / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "interface.kind"), "narrow");
  EXPECT_EQ(csv.at(1, "interface.kind"), "wide");
  EXPECT_EQ(csv.at(1, "run_dir"), "runs/001_kind-wide_s1");
  const json wide = read_json(out / "runs" / "001_kind-wide_s1" / "summary.json");
  EXPECT_EQ(wide["inputs"]["interface"]["kind"]["value"], "wide");
  EXPECT_DOUBLE_EQ(wide["inputs"]["interface"]["strength_ratio"]["value"].get<double>(), 0.7);
  // The same structure seed: only the interfaces differ.
  EXPECT_NE(csv.at(0, "strength_normalized"), csv.at(1, "strength_normalized"));
  const json summary = read_json(out / "summary.json");
  ASSERT_TRUE(summary.contains("paper_checks"));
  EXPECT_EQ(summary["paper_checks"][0]["check"], "fracture energy wide/narrow");
}

TEST(StudySweepCli, ABadVaryKeyExitsWith2NamingItAndWritesNothing) {
  const fs::path out = scratch("study_badkey");
  const auto r =
      run(kBin,
          "sweep --scene " + kTiny + " --vary interface.strenght_ratio=0.5,1 --out " + out.string(),
          "study_badkey");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.stderr_lines.size(), 1u) << joined(r.stderr_lines);
  EXPECT_NE(r.stderr_lines[0].find("interface.strenght_ratio"), std::string::npos);
  EXPECT_NE(r.stderr_lines[0].find("interface.strength_ratio"), std::string::npos);  // the fix
  EXPECT_TRUE(empty_or_absent(out));

  // A value out of range, an option of the other command, no command: the same contract.
  for (const std::string& args : {std::string("sweep --vary interface.strength_ratio=0.5,1000"),
                                  std::string("sweep --sizes 1,0.8"), std::string("")}) {
    const auto e =
        run(kBin, args + " --scene " + kTiny + " --out " + out.string(), "study_badvalue");
    EXPECT_EQ(e.exit_code, 2) << args;
    EXPECT_EQ(e.stderr_lines.size(), 1u) << args << ": " << joined(e.stderr_lines);
    EXPECT_TRUE(empty_or_absent(out)) << args;
  }
}

TEST(StudyClaimsCli, JudgesThePartsAndExitsZeroWhateverTheVerdicts) {
  // A synthetic fig6 folder (no runs needed: claims reads sweep.csv alone). Strength 0.6 and 2.4
  // at three seeds (ratio 4, above C1's [1.5, 3]): a claim not reproduced is a result, exit 0.
  const fs::path part = scratch("study_claims_fig6"), out = scratch("study_claims_out");
  fs::create_directories(part);
  {
    std::ofstream csv(part / "sweep.csv");
    csv << "index,interface.strength_ratio,seed,status,strength_normalized\n";
    for (int i = 0; i < 6; ++i)
      csv << i << "," << (i < 3 ? "0.5" : "2.5") << "," << i % 3 + 1 << ",complete,"
          << (i < 3 ? 0.6 : 2.4) * (1.0 + 0.02 * (i % 3 - 1)) << "\n";
  }
  const auto r =
      run(kBin, "claims --part fig6=" + part.string() + " --out " + out.string(), "study_claims");
  ASSERT_EQ(r.exit_code, 0) << joined(r.stderr_lines);
  const json doc = read_json(out / "claims.json");
  ASSERT_EQ(doc["claims"].size(), 9u);
  EXPECT_EQ(doc["claims"][0]["id"], "C1");
  EXPECT_EQ(doc["claims"][0]["verdict"], "not reproduced");
  EXPECT_NEAR(doc["claims"][0]["value"].get<double>(), 4.0, 1e-9);  // 2.4 / 0.6, 12 digits in CSV
  EXPECT_EQ(doc["claims"][5]["hint"], "part fig8 missing");
  EXPECT_NE(read_file(out / "claims.md").find("| C1 "), std::string::npos);
  EXPECT_EQ(read_json(out / "summary.json")["verdicts"]["C1"], "not reproduced");
}

TEST(StudyClaimsCli, ABadPartExitsWith2NamingTheOption) {
  const fs::path empty = scratch("study_claims_empty"), out = scratch("study_claims_bad");
  fs::create_directories(empty);
  // No '=', an unknown name, a missing folder, a folder without sweep.csv, no --part at all.
  for (const std::string& part : {std::string("--part fig6"), "--part fig7=" + empty.string(),
                                  "--part fig6=" + (empty / "absent").string(),
                                  "--part fig6=" + empty.string(), std::string("")}) {
    const auto r = run(kBin, "claims " + part + " --out " + out.string(), "study_claims_bad");
    EXPECT_EQ(r.exit_code, 2) << part;
    ASSERT_EQ(r.stderr_lines.size(), 1u) << part << ": " << joined(r.stderr_lines);
    EXPECT_NE(r.stderr_lines[0].find("--part"), std::string::npos) << r.stderr_lines[0];
    EXPECT_TRUE(empty_or_absent(out)) << part;
  }
}

TEST(StudyConvergenceCli, NamesTheCheapestSettingAndWritesTheTable) {
  const fs::path out = scratch("study_convergence");
  const auto r = run(kBin,
                     "convergence --no-snapshots --scene " + kTiny +
                         " --set bending.max_angle_deg=4 --sizes 1.0,1.2 --tolerance 0.2 --out " +
                         out.string(),
                     "study_convergence");
  ASSERT_EQ(r.exit_code, 0) << joined(r.stderr_lines);
  const Csv csv = read_csv(out / "convergence.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "mca.automaton_size_um"), "1.2");  // coarse to fine
  EXPECT_EQ(csv.at(1, "is_reference"), "true");
  EXPECT_EQ(csv.at(1, "max_error"), "0");
  const json s = read_json(out / "summary.json");
  EXPECT_EQ(s["command"], "convergence");
  const json& ev = s["convergence"];
  EXPECT_EQ(ev["reference"]["settings"]["mca.automaton_size_um"], "1.0");
  // The verdict follows the table: d = 1.2 is chosen exactly when its errors are within 20 %.
  const bool within = csv.at(0, "within_tolerance") == "true";
  EXPECT_EQ(!s["cheapest_within_tolerance"].is_null(), within);
  if (within) {
    EXPECT_EQ(s["cheapest_within_tolerance"]["mca.automaton_size_um"], "1.2");
  }
  EXPECT_NE(r.stdout_text.find(s["verdict"].get<std::string>()), std::string::npos)
      << r.stdout_text;
  if (s["plots"]["made"].get<bool>()) {
    EXPECT_TRUE(fs::exists(out / "convergence.png"));
    EXPECT_TRUE(fs::exists(out / "convergence.svg"));
  }
}

TEST(StudyRateCli, TablesTheChangeFromTheSlowestSpeedAgainstTheSeedSpread) {
  const fs::path out = scratch("study_rate");
  const auto r =
      run(kBin,
          "rate --no-snapshots --scene " + kTiny +
              " --set bending.max_angle_deg=2 --speeds 4,2 --spread-seeds 1 --out " + out.string(),
          "study_rate");
  ASSERT_EQ(r.exit_code, 0) << joined(r.stderr_lines);
  const Csv csv = read_csv(out / "rate.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.at(0, "speed_m_per_s"), "2");  // the slowest first: the reference
  EXPECT_EQ(csv.at(0, "strength_normalized_change"), "0");
  const json s = read_json(out / "summary.json");
  EXPECT_EQ(s["command"], "rate");
  // Two seeds at the fastest speed: the spread is their sample standard deviation.
  EXPECT_EQ(s["rate"]["seed_spread"][0]["spread"]["strength_normalized"]["n"], 2);
  EXPECT_EQ(read_csv(out / "elastic_linearity.csv").rows.size(), 2u);
  EXPECT_NE(r.stdout_text.find(s["verdict"].get<std::string>()), std::string::npos);
  // A second speed list is needed: one speed has no reference to differ from.
  const auto bad = run(kBin, "rate --scene " + kTiny + " --speeds 4 --out " + out.string() + "_1",
                       "study_rate_bad");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(out.string() + "_1/summary.json"));
}

}  // namespace
