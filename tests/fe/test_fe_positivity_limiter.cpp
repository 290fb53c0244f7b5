// The positivity limiter of the FE's plastic-strain field (fe_verify/include/cermet/fe/
// positivity_limiter.hpp, docs/theory/fe-output.md §2), on one Q2 cell with Gauss nodes: the
// Bernstein form must reproduce the nodal values, a plastic front must undershoot before and
// nowhere after limiting, and the limiter must keep the cell mean and leave non-negative
// polynomials alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cermet/fe/positivity_limiter.hpp"

using cermet::fe::PositivityLimiter;

namespace {

// Three-point Gauss rule on [0, 1]: nodes and weights (exact for degree 5 per direction, so it
// integrates the biquadratic polynomial exactly: the reference for the cell mean).
const double kG[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
const double kW[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};

std::vector<std::array<double, 2>> gauss_nodes() {
  std::vector<std::array<double, 2>> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) p.push_back({kG[i], kG[j]});
  return p;
}

double gauss_mean(const std::vector<double>& v) {
  double m = 0;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m += kW[i] * kW[j] * v[3 * j + i];
  return m;
}

/// Smallest value of the polynomial on a 201 × 201 grid of the cell, corners included.
double cell_minimum(const PositivityLimiter& l, const std::vector<double>& v) {
  const auto b = l.bernstein_coefficients(v);
  double lowest = 1e300;
  for (int j = 0; j <= 200; ++j)
    for (int i = 0; i <= 200; ++i) lowest = std::min(lowest, l.value(b, i / 200.0, j / 200.0));
  return lowest;
}

}  // namespace

TEST(PositivityLimiter, BernsteinFormReproducesTheNodalValues) {
  const PositivityLimiter l(2, gauss_nodes());
  const std::vector<double> v = {0.3, -1.0, 2.0, 0.0, 5.0, 1.5, -0.25, 0.75, 4.0};
  const auto b = l.bernstein_coefficients(v);
  const auto nodes = gauss_nodes();
  // Round-off of a 9 × 9 inverse of O(1) entries: 1e-12 on values of O(1).
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_NEAR(l.value(b, nodes[i][0], nodes[i][1]), v[i], 1e-12) << "node " << i;
}

TEST(PositivityLimiter, PlasticFrontUndershootsAndIsLimitedKeepingItsMean) {
  const PositivityLimiter l(2, gauss_nodes());
  // Yielded at one corner Gauss point only: a plastic front entering the cell.
  std::vector<double> v(9, 0.0);
  v[8] = 0.02;
  const double before = cell_minimum(l, v);
  // The interpolant of a single positive node undershoots by a sizeable fraction of it (the
  // Lagrange functions of the other nodes are negative between them): this is what the limiter
  // is for. 5 % of the peak is far above round-off and below the measured undershoot.
  EXPECT_LT(before, -0.05 * 0.02);
  const double mean = gauss_mean(v);
  const double theta = l.limit(v);
  EXPECT_GT(theta, 0.0);
  EXPECT_LT(theta, 1.0);
  // Nowhere negative on the whole cell, beyond round-off of the 201² evaluations (1e-15 of 0.02).
  EXPECT_GE(cell_minimum(l, v), -1e-15);
  // The cell mean is kept to round-off.
  EXPECT_NEAR(gauss_mean(v), mean, 1e-15);
  for (const double x : v) EXPECT_GE(x, 0.0);
}

TEST(PositivityLimiter, LeavesNonNegativePolynomialsAlone) {
  const PositivityLimiter l(2, gauss_nodes());
  // ξ η (1 + ξ): non-negative on the cell, its Bernstein coefficients too.
  std::vector<double> v;
  for (const auto& p : gauss_nodes()) v.push_back(p[0] * p[1] * (1 + p[0]));
  const auto copy = v;
  EXPECT_EQ(l.limit(v), 1.0);
  EXPECT_EQ(v, copy);
  std::vector<double> constant(9, 0.007);
  EXPECT_EQ(l.limit(constant), 1.0);
}

TEST(PositivityLimiter, RefusesNodesThatDoNotDetermineThePolynomial) {
  auto nodes = gauss_nodes();
  nodes[4] = nodes[3];  // two nodes at one place
  EXPECT_THROW(PositivityLimiter(2, nodes), std::invalid_argument);
  EXPECT_THROW(PositivityLimiter(1, gauss_nodes()), std::invalid_argument);
}
