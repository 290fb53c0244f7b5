// Seed statistics (pipelines/study/statistics.hpp) against references nobody here wrote: printed
// Student-t tables, the textbook interval of a small sample, and the coverage that defines a 95 %
// interval, measured by Monte Carlo on normal samples.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "study/statistics.hpp"

namespace cs = cermet::study;

TEST(StudyStatistics, StudentQuantilesMatchPrintedTables) {
  // Two-sided 95 % critical values as printed in t tables (4-5 significant digits): the tolerance
  // is the tables' rounding.
  EXPECT_NEAR(cs::student_t_quantile(0.975, 1), 12.706, 5e-4);
  EXPECT_NEAR(cs::student_t_quantile(0.975, 2), 4.303, 5e-4);
  EXPECT_NEAR(cs::student_t_quantile(0.975, 4), 2.776, 5e-4);
  EXPECT_NEAR(cs::student_t_quantile(0.975, 9), 2.262, 5e-4);
  EXPECT_NEAR(cs::student_t_quantile(0.975, 1e6), 1.960, 5e-4);  // the normal limit
}

TEST(StudyStatistics, MeanIntervalOfASmallSample) {
  // {1..5}: mean 3, s = sqrt(2.5); half-width t_{0.975,4} s / sqrt 5 = 1.96324 (hand computed
  // from the tabulated 2.776445; 1e-5 is that value's rounding).
  const cs::Sample s = cs::sample_of({1, 2, 3, 4, 5, NAN});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.std, std::sqrt(2.5), 1e-14);
  const cs::Interval ci = cs::mean_interval(s);
  ASSERT_TRUE(ci.defined);
  EXPECT_NEAR(ci.half_width(), 1.96324, 1e-5);
  EXPECT_NEAR(0.5 * (ci.low + ci.high), 3.0, 1e-14);
  // One seed is an anecdote: no interval, and every criterion is then "not resolved".
  EXPECT_FALSE(cs::mean_interval(cs::sample_of({7.0})).defined);
  EXPECT_EQ(cs::verdict_in_range(cs::mean_interval(cs::sample_of({7.0})), 0, 10),
            cs::Verdict::not_resolved);
}

TEST(StudyStatistics, WelchEqualsPooledForEqualSpreadsAndSizes) {
  // With equal n and s the Welch dof is 2n - 2 and the interval is the pooled two-sample one:
  // d -+ t_{0.975, 8} s sqrt(2/n); t_{0.975,8} = 2.306004 (table).
  const cs::Sample a{10.0, 2.0, 5}, b{7.0, 2.0, 5};
  const cs::Interval d = cs::difference_interval(a, b);
  ASSERT_TRUE(d.defined);
  EXPECT_NEAR(d.half_width(), 2.306004 * 2.0 * std::sqrt(2.0 / 5.0), 1e-5);
  EXPECT_NEAR(0.5 * (d.low + d.high), 3.0, 1e-12);
}

TEST(StudyStatistics, VerdictsOfAnIntervalAgainstARange) {
  EXPECT_EQ(cs::verdict_in_range({1.6, 2.4, true}, 1.5, 2.5), cs::Verdict::reproduced);
  EXPECT_EQ(cs::verdict_in_range({2.6, 3.0, true}, 1.5, 2.5), cs::Verdict::not_reproduced);
  EXPECT_EQ(cs::verdict_in_range({0.9, 1.2, true}, 1.5, INFINITY), cs::Verdict::not_reproduced);
  EXPECT_EQ(cs::verdict_in_range({1.4, 1.8, true}, 1.5, 2.5), cs::Verdict::not_resolved);
  EXPECT_STREQ(cs::verdict_name(cs::Verdict::not_resolved), "not resolved");
}

namespace {

/// Fraction of `trials` 95 % intervals (from `make`) that contain `truth`, samples of size n drawn
/// from normal distributions with a fixed seed.
template <class Make>
double coverage(int trials, Make make, double truth) {
  int hits = 0;
  for (int t = 0; t < trials; ++t) hits += make(t).contains(truth) ? 1 : 0;
  return double(hits) / double(trials);
}

}  // namespace

TEST(StudyStatistics, IntervalsCoverTheirLevel) {
  // The definition of a 95 % interval: over repeated samples it contains the truth 95 % of the
  // time. 4000 trials: binomial sd sqrt(.95 .05 / 4000) = 0.0034; tolerance 0.012 (3.5 sd).
  std::mt19937_64 rng(20261217);
  const auto draw = [&](double mu, double sigma, int n) {
    std::normal_distribution<double> g(mu, sigma);
    std::vector<double> v(n);
    for (auto& x : v) x = g(rng);
    return cs::sample_of(v);
  };
  const int trials = 4000;
  EXPECT_NEAR(coverage(
                  trials, [&](int) { return cs::mean_interval(draw(5.0, 1.0, 5)); }, 5.0),
              0.95, 0.012);
  // Welch with unequal spreads and sizes (the case it exists for). Welch's dof is an
  // approximation that runs slightly liberal for the smallest samples (n = 3 beside a spread 4x
  // larger: 0.935 measured), so the sizes are those of the study's points (5 and 6 seeds).
  EXPECT_NEAR(
      coverage(
          trials,
          [&](int) { return cs::difference_interval(draw(3.0, 0.5, 5), draw(1.0, 2.0, 6)); }, 2.0),
      0.95, 0.012);
  // Ratio by the log-delta method: accurate for coefficients of variation of ~10 %, as the
  // strength and angle metrics have over seeds.
  EXPECT_NEAR(
      coverage(
          trials, [&](int) { return cs::ratio_interval(draw(2.0, 0.2, 5), draw(1.0, 0.1, 5)); },
          2.0),
      0.95, 0.012);
}

// The paired ratio over common seeds: each "structure" k draws a value x_k with a 30 % spread,
// the changed sweep gives x_k·ρ·e^{ε_k} with a 2 % log noise ε_k; the interval of the geometric
// mean ratio must cover ρ = 1.1 at its level (exact for log-normal noise: a t interval of the
// logs' mean), and it is far narrower than the unpaired interval of the same data, which carries
// the structures' spread: expected width ratio ~ (2 % · t_{.975,4}) / (√2 · ~27 % cv · t_Welch)
// ≈ 0.07, asserted below 0.2 for margin over the trials' scatter. Same 4000 trials and tolerance as
// above.
TEST(StudyStatistics, PairedRatioCoversItsLevelAndRemovesTheStructureSpread) {
  std::mt19937_64 rng(20261221);
  std::normal_distribution<double> structure(1.0, 0.3), noise(0.0, 0.02);
  const double rho = 1.1;
  double paired_width = 0.0, unpaired_width = 0.0;
  const auto make = [&](int) {
    std::vector<double> a(5), b(5);
    for (int k = 0; k < 5; ++k) {
      b[k] = std::abs(structure(rng)) + 0.1;
      a[k] = b[k] * rho * std::exp(noise(rng));
    }
    const cs::PairedRatio p = cs::paired_ratio(a, b);
    paired_width += p.interval.high - p.interval.low;
    const cs::Interval u = cs::ratio_interval(cs::sample_of(a), cs::sample_of(b));
    unpaired_width += u.high - u.low;
    return p.interval;
  };
  EXPECT_NEAR(coverage(4000, make, rho), 0.95, 0.012);
  EXPECT_LT(paired_width, 0.2 * unpaired_width);
  // Undefined where a log ratio is: a zero, a sign change, a missing value; one pair gives a value
  // but no interval.
  EXPECT_FALSE(cs::paired_ratio({1.0, 0.0}, {1.0, 1.0}).interval.defined);
  EXPECT_FALSE(cs::paired_ratio({1.0, -1.0}, {1.0, 1.0}).interval.defined);
  EXPECT_FALSE(cs::paired_ratio({1.0, NAN}, {1.0, 1.0}).interval.defined);
  const cs::PairedRatio one = cs::paired_ratio({2.0}, {1.0});
  EXPECT_DOUBLE_EQ(one.value, 2.0);
  EXPECT_TRUE(std::isnan(cs::paired_ratio({1.0, 0.0}, {1.0, 1.0}).value));
  EXPECT_FALSE(one.interval.defined);
  EXPECT_THROW(cs::paired_ratio({1.0}, {1.0, 2.0}), std::invalid_argument);
}
