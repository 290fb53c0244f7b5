#pragma once
// Statistics over structure seeds: a point of a study is a distribution over random structures,
// so every reported value carries its sample, and every comparison carries a 95 % interval.
// Rules: docs/theory/statistics.md (Student-t intervals of means, Welch intervals of differences,
// log-delta intervals of ratios, and the three verdicts of an interval against a criterion).
#include <limits>
#include <string>
#include <vector>

namespace cermet::study {

/// The values of one metric at one point: mean, sample standard deviation (n - 1), count.
struct Sample {
  double mean = 0.0;
  double std = 0.0;  ///< 0 for n = 1 (and the interval is then undefined)
  long n = 0;
};

/// A confidence interval; `defined` is false when the data cannot give one (n < 2, a zero or
/// sign-changing denominator of a ratio, non-finite input).
struct Interval {
  double low = 0.0;
  double high = 0.0;
  bool defined = false;
  double half_width() const { return 0.5 * (high - low); }
  bool contains(double x) const { return defined && low <= x && x <= high; }
};

/// The finite values of `values` as a sample (non-finite entries are skipped).
Sample sample_of(const std::vector<double>& values);

/// Quantile t_{p, dof} of Student's t distribution (dof may be fractional: Welch). p in (0, 1).
double student_t_quantile(double p, double dof);

/// Two-sided interval of the mean at `level`: mean -+ t_{(1+level)/2, n-1} std / sqrt(n).
Interval mean_interval(const Sample& s, double level = 0.95);

/// Welch interval of mean(a) - mean(b) (unequal variances, Welch-Satterthwaite dof). Undefined
/// unless both samples have n >= 2. Both spreads zero: the degenerate interval [d, d].
Interval difference_interval(const Sample& a, const Sample& b, double level = 0.95);

/// Interval of mean(a) / mean(b) by the delta method on log: ln(a/b) -+ t sqrt(cv_a^2/n_a +
/// cv_b^2/n_b) with Welch dof, exponentiated (so it stays positive). Undefined unless both means
/// have the same sign and are nonzero and n >= 2 for both.
Interval ratio_interval(const Sample& a, const Sample& b, double level = 0.95);

/// The ratio of two sweeps run on the same structures, seed by seed: a[k] and b[k] are one seed's
/// values in each. Its value is the geometric mean of the per-seed ratios a[k]/b[k], its interval
/// the Student-t interval (n - 1 dof) of their logarithms' mean, exponentiated: the paired test,
/// which removes the spread between structures that the unpaired ratio_interval carries
/// (docs/theory/statistics.md §2). Undefined unless n >= 2 and every value is finite, nonzero and
/// of one sign; a and b of different lengths are a programming error (std::invalid_argument).
struct PairedRatio {
  double value = std::numeric_limits<double>::quiet_NaN();  ///< NaN where undefined
  Interval interval;
  long n = 0;
};
PairedRatio paired_ratio(const std::vector<double>& a, const std::vector<double>& b,
                         double level = 0.95);

/// The interval cut to [low, high], the support of the quantity (a share's mean lies in [0, 1]).
Interval clipped(Interval i, double low, double high);

/// What an interval says about a criterion "the value lies in [low, high]" (either bound may be
/// -inf/+inf): reproduced when the whole interval lies inside, not reproduced when it lies wholly
/// outside, not resolved when it straddles a bound or is undefined.
enum class Verdict { reproduced, not_reproduced, not_resolved };
Verdict verdict_in_range(const Interval& value, double low, double high);
const char* verdict_name(Verdict v);  ///< "reproduced", "not reproduced", "not resolved"

}  // namespace cermet::study
