// Load-curve comparison on curves known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "compare/curves.hpp"

namespace {
using cermet::compare::compare_curves;
using cermet::compare::Curve;
using cermet::compare::interpolate;

Curve line(double slope, double x_max, int n) {
  Curve c;
  for (int k = 0; k <= n; ++k) {
    c.x.push_back(x_max * k / n);
    c.y.push_back(slope * c.x.back());
  }
  return c;
}
}  // namespace

// Linear interpolation is exact on a line (round-off only: 1e-12 relative).
TEST(Curves, InterpolationIsExactOnALineAndUndefinedOutside) {
  const Curve c = line(2.0, 3.5, 7);
  EXPECT_NEAR(interpolate(c, 1.234), 2.468, 1e-12);
  EXPECT_TRUE(std::isnan(interpolate(c, 3.6)));
  EXPECT_TRUE(std::isnan(interpolate(c, -0.1)));
}

// a = 1.1·b: the difference at the end is +10 %; over [x/2, x] the largest |a − b| is at the end,
// 0.1·b(x), so the normalised maximum is 0.1 as well. A b that is sampled on another abscissa
// (the FE's load steps vs the MCA's output rows) changes nothing on lines.
TEST(Curves, ProportionalCurvesDifferByTheirRatio) {
  const auto d = compare_curves(line(1.1, 3.5, 700), line(1.0, 3.5, 10), 1.75, 3.5);
  EXPECT_NEAR(d.relative_difference_end, 0.1, 1e-12);
  EXPECT_NEAR(d.max_difference_over_end, 0.1, 1e-12);
  EXPECT_EQ(d.samples, 50);
}

// A ringing curve a = b·(1 + 0.2 sin(2πx/0.5)) ends on a node (x = 3.5: sin(14π) = 0) — the
// end difference is zero, but the maximum over the window sees the ±20 % ringing:
// max |0.2 sin| · b(x)/b(3.5) over x ∈ [1.75, 3.5], at x = 3.375 (sin = 1): 0.2·3.375/3.5 = 0.193.
// 50 samples hit x = 3.375 only approximately: tolerance 0.01.
TEST(Curves, RingingShowsInTheWindowNotAtANode) {
  Curve a = line(1.0, 3.5, 3500);
  for (std::size_t k = 0; k < a.x.size(); ++k) a.y[k] *= 1.0 + 0.2 * std::sin(2 * M_PI * a.x[k] / 0.5);
  const auto d = compare_curves(a, line(1.0, 3.5, 10), 1.75, 3.5);
  EXPECT_NEAR(d.relative_difference_end, 0.0, 1e-9);
  EXPECT_NEAR(d.max_difference_over_end, 0.2 * 3.375 / 3.5, 0.01);
}
