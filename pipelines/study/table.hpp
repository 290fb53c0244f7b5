#pragma once
// What a study keeps of each run, and the tables made of it: sweep.csv (one row per run),
// sweep_stats.csv (mean, spread and 95 % interval of the mean over the seeds of each point) and
// the paper's checks evaluated on the table. Records are JSON so that ranks can send them to
// rank 0 as text and the serial and MPI sweeps write their tables from the same values.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/plan.hpp"

namespace cermet::study {

/// A column of the per-run table: its CSV name and where its value sits in a run's summary.json
/// (a JSON pointer). Missing values (a critical angle never reached, a metric an older solver does
/// not write) give empty cells.
struct ResultColumn {
  std::string name;
  std::string pointer;
};
/// Strength, critical angle, fracture energy, broken bonds by type, interface share, breaks by
/// cause, mode, slopes (by mandrel travel and by beam deflection), the load points' share of the
/// plastic work, interface gradients, steps and automata — the columns every study table carries.
const std::vector<ResultColumn>& result_columns();
/// The metrics that get mean and spread over seeds (numeric result columns plus wall time).
const std::vector<std::string>& statistic_metrics();

/// The part of a run's summary the study keeps (results, performance, model size, version).
nlohmann::json summary_digest(const nlohmann::json& summary);

/// One run's record: plan facts, status ("complete" or "failed"), reuse, error, and its digest.
nlohmann::json make_record(const PlannedRun& run, const std::string& status, bool reused,
                           const nlohmann::json& summary, const std::string& error = {});

/// A record's value of a result column or metric (null when absent).
nlohmann::json record_value(const nlohmann::json& record, const std::string& name);

/// "%.12g" for numbers, true/false, quoted text when it holds a comma or quote, "" for null.
std::string csv_cell(const nlohmann::json& value);

/// sweep.csv: index, the varied keys, seed, status, every result column, wall_time_s, run_dir.
std::string sweep_csv(const std::vector<Axis>& axes, const std::vector<nlohmann::json>& records);

/// Mean, sample standard deviation (0 for one value), min, max and count of the values that
/// exist, and the 95 % Student-t interval of the mean: ci95_low, ci95_high, ci95_half (null for
/// n < 2). From sample_of() and mean_interval() (docs/theory/statistics.md §1, §4).
nlohmann::json statistics(const std::vector<double>& values);

/// One row per point (combination of the varied values, in plan order) over its seeds.
nlohmann::json point_statistics(const std::vector<Axis>& axes, std::size_t seeds_per_point,
                                const std::vector<nlohmann::json>& records);

/// sweep_stats.csv from point_statistics(): the varied keys, runs, failed_runs, then per metric
/// <m>_mean, <m>_std, <m>_min, <m>_max, <m>_n, <m>_ci95_low, <m>_ci95_high, <m>_ci95_half (empty
/// where undefined), then fracture_modes.
std::string stats_csv(const std::vector<Axis>& axes, const nlohmann::json& stats);

/// The seed paper's trends checked on the sweep's runs, when it varies interface.strength_ratio
/// or interface.kind alone; otherwise an empty array. The checks a claim shares (strength, angle
/// and energy ratios, the fracture mode, the interface gradient, the hardening slope) are that
/// claim judged by claims.hpp on the sweep's table (the lowest and highest ratio standing for
/// 0.5 and 2.5): value, 95 % interval, criterion, verdict, `passed` (= verdict reproduced), and a
/// `note` with the claim's hints. The trends of the means alone say `basis`. Reported, never tuned
/// for.
nlohmann::json paper_checks(const std::vector<Axis>& axes,
                            const std::vector<nlohmann::json>& records);

}  // namespace cermet::study
