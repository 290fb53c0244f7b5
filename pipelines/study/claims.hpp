#pragma once
// The seed paper's claims checked one by one on a study's parts (each part one `cermet-study
// sweep` folder, read from its sweep.csv): for each claim the paper's words, the quantity that
// stands for them, the per-point samples it is made of, its value with a 95 % interval, the range
// fixed for the words before the results, and the verdict. The sweep's own paper checks
// (table.hpp) judge the quantities they share with these claims through the same functions.
// Rules: docs/theory/paper-claims.md (claims, ranges, the lower-bound rule of unfailed specimens)
// and docs/theory/statistics.md (intervals, verdicts).
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/plan.hpp"
#include "study/statistics.hpp"

namespace cermet::study {

/// A part's run table (its sweep.csv): text cells by column name.
class RunTable {
 public:
  /// Parses CSV text (header line, then one row per line; quoted cells with doubled quotes, as
  /// csv_cell() writes them). Throws io::InputError naming `origin` for a row of the wrong width.
  static RunTable parse(const std::string& text, const std::string& origin);
  /// Reads a sweep.csv; throws io::InputError naming the file when it cannot be read.
  static RunTable read(const std::filesystem::path& file);
  /// The table sweep_csv() makes of these records (the same cells as the file it writes).
  static RunTable of_records(const std::vector<Axis>& axes,
                             const std::vector<nlohmann::json>& records);

  bool has(const std::string& column) const { return index_.count(column) > 0; }
  std::size_t rows() const { return cells_.size(); }
  /// The cell's text; "" when the column is absent.
  const std::string& cell(std::size_t row, const std::string& column) const;
  /// The cell as a number: NaN when empty or not a number; true/false read as 1/0.
  double number(std::size_t row, const std::string& column) const;
  /// The distinct numeric values of `column`, ascending, each with its first cell's text.
  std::vector<std::pair<double, std::string>> distinct_numbers(const std::string& column) const;
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> cells_;
};

/// A study's parts by name (fig6, wide_linear, wide_power, modified, fig8, fig8_resolution,
/// resolution).
using Parts = std::map<std::string, RunTable>;
/// The part names the claims read.
const std::vector<std::string>& claim_part_names();

/// The varied values that pick a point, e.g. {{"interface.strength_ratio", "0.5"}}; numbers
/// compare as numbers ("1" is "1.0").
using Point = std::vector<std::pair<std::string, std::string>>;

/// A metric's values at one point of one part, over its complete runs.
struct PointSample {
  std::string part;
  Point point;
  std::string metric;
  Sample sample;
  /// Values that only bound the metric from below: specimens that had not failed by the angle
  /// limit (paper-claims.md §2).
  long lower_bounds = 0;
  long complete_runs = 0;
  long failed_runs = 0;  ///< rows at the point whose status is not "complete" (left out)
  /// Runs whose gradient state was not pre-fracture (gradient_broken_bonds > 0): flagged only.
  long cracked_gradient_runs = 0;
  std::vector<long> seeds;     ///< the complete runs' structure seeds, in table order
  std::vector<double> values;  ///< the metric of each of those runs (NaN where its cell is empty)
  bool part_missing = false;
  std::string label() const;  ///< "fig6 strength_ratio=2.5"
};

/// The sample of `metric` at `point` of `part` (part_missing when `parts` has no such part).
/// With `seeds`, only runs of those seeds. critical_angle_deg: an empty cell of a complete run
/// takes the run's final_angle_deg as a lower bound; fracture_energy_normalized_deg of a run with
/// specimen_failed = false is a lower bound (paper-claims.md §2).
PointSample sample_at(const Parts& parts, const std::string& part, const Point& point,
                      const std::string& metric, const std::vector<long>* seeds = nullptr);

/// A quantity judged against a range: its value (ratio of means, or mean), 95 % interval,
/// verdict and the automatic hints that say why (n = 1, a straddled bound, a lower bound, ...).
struct Judgement {
  double value = std::numeric_limits<double>::quiet_NaN();
  Interval interval;
  Verdict verdict = Verdict::not_resolved;
  std::string bound;  ///< "" exact, "lower" / "upper" a bound of the true value, "both" neither
  std::vector<std::string> hints;
};

/// mean(a) / mean(b) (log-delta interval) in [low, high]. Lower-bound values in `a` make the
/// ratio a lower bound, in `b` an upper bound: a bound is reproduced when its interval lies
/// inside the range, not reproduced when it lies beyond the range on the side it bounds, else not
/// resolved (paper-claims.md §2).
Judgement judge_ratio(const PointSample& a, const PointSample& b, double low, double high);

/// A share's mean (Student-t interval clipped to [0, 1], its support) in [low, high].
Judgement judge_share(const PointSample& s, double low, double high);

/// The specification of a ratio claim: mean(metric at the numerator) / mean(at the denominator)
/// in [low, high].
struct RatioClaim {
  std::string id;
  std::string title;
  std::string paper;  ///< the paper's words, quoted
  std::string metric;
  std::string num_part;
  Point num_point;
  std::string den_part;
  Point den_point;
  double low = 0.0;
  double high = std::numeric_limits<double>::infinity();
  bool same_seeds = false;  ///< the denominator only over the numerator's seeds
};

/// The paper's ratio claims with their fixed ranges (paper-claims.md §3): "C1" strength x2,
/// "C2" critical angle and "C3" fracture energy x10 (ratio 2.5 over 0.5, part fig6), "C6" the
/// interface gradient narrow/wide 2-3x and "C8" the hardening slope wide/narrow +30-40 % (part
/// fig8). Throws std::out_of_range for another id.
RatioClaim paper_ratio_claim(const std::string& id);
/// C7's rule for one metric: wide over narrow above 1 (points to be filled in by the caller).
RatioClaim wide_over_narrow_claim(const std::string& metric);

/// The claim as JSON: id, title, paper, quantity, points (mean, std, n per point), value,
/// interval, criterion, verdict, hint, and `reason` ("" for the note writer) unless reproduced.
nlohmann::json evaluate_ratio_claim(const RatioClaim& claim, const Parts& parts);

/// C4 on `part` varying `key` (the interface strength ratio): the interface share's interval
/// wholly above 0.5 at every ratio <= 0.7 and wholly below at every ratio >= 1.6; the share at
/// every ratio and the first ratio whose interval lies below 0.5.
nlohmann::json evaluate_mode_change_claim(const Parts& parts, const std::string& part,
                                          const std::string& key);
/// C5: the interface share at `ratio` (2.5) in [0, 0.1].
nlohmann::json evaluate_intact_interface_claim(const Parts& parts, const std::string& part,
                                               const std::string& key, const std::string& ratio);

/// Every claim, the modified layer (no claim in the paper) and the informational tables.
nlohmann::json evaluate_claims(const Parts& parts);
/// claims.md: the claims table, then the informational tables.
std::string claims_markdown(const nlohmann::json& claims);

}  // namespace cermet::study
