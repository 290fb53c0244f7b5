// Plastic-zone overlap on synthetic fields: two discs on a fine grid against the closed-form
// intersection over union of two circles, and the degenerate cases.
#include <gtest/gtest.h>

#include <cmath>

#include "compare/fields.hpp"
#include "compare/plastic_zone.hpp"

namespace {

using cermet::compare::Grid;
using cermet::compare::zone_overlap;

/// Indicator-like field: 1e-3 inside the disc of radius r about (cx, cy), 0 outside.
std::vector<double> disc(const Grid& g, double cx, double cy, double r) {
  std::vector<double> v(g.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double dx = g.x(i) - cx, dy = g.y(j) - cy;
      if (dx * dx + dy * dy < r * r) v[g.index(i, j)] = 1e-3;
    }
  return v;
}

/// IoU of two discs of radius R with centres d apart (d ≤ 2R).
double disc_iou(double R, double d) {
  const double lens = 2 * R * R * std::acos(d / (2 * R)) - 0.5 * d * std::sqrt(4 * R * R - d * d);
  return lens / (2 * M_PI * R * R - lens);
}

}  // namespace

// A 400 × 400 grid of spacing 0.05 over 20 × 20; discs of radius 5. The pixelated areas differ from
// the exact ones by O(perimeter · h) / area ≈ 2πR·h/(πR²)·½ = h/R = 1 % in each of the three
// areas; the ratio is then within ~2 %: tolerance 0.02 (absolute on an IoU of 0.2–1).
TEST(PlasticZone, TwoDiscsMatchTheClosedFormIntersectionOverUnion) {
  Grid g;
  g.nx = g.ny = 400;
  g.spacing_m = 0.05;
  const std::vector<std::uint8_t> mask(g.size(), 1);
  const double R = 5;
  for (double d : {0.0, 1.0, 2.5, 5.0, 8.0}) {
    const auto a = disc(g, 10 - 0.5 * d, 10, R), b = disc(g, 10 + 0.5 * d, 10, R);
    const auto z = zone_overlap(a, b, mask, 1e-4);
    EXPECT_NEAR(z.intersection_over_union(), disc_iou(R, d), 0.02) << "d = " << d;
    // Each disc's area fraction: πR²/400 = 0.196.
    EXPECT_NEAR(z.area_fraction_a(), M_PI * R * R / 400.0, 0.005) << "d = " << d;
  }
}

TEST(PlasticZone, DisjointZonesGiveZeroAndNoPlasticityGivesNoValue) {
  Grid g;
  g.nx = g.ny = 100;
  g.spacing_m = 0.2;
  const std::vector<std::uint8_t> mask(g.size(), 1);
  const auto a = disc(g, 4, 10, 3), b = disc(g, 16, 10, 3);
  EXPECT_EQ(zone_overlap(a, b, mask, 1e-4).intersection_over_union(), 0.0);
  const std::vector<double> zero(g.size(), 0.0);
  EXPECT_TRUE(std::isnan(zone_overlap(zero, zero, mask, 1e-4).intersection_over_union()));
}

// Only masked points with finite values on both sides count: a NaN half of b (no FE sample
// there) and a mask that hides the other half leave no compared point.
TEST(PlasticZone, MaskAndMissingValuesAreExcluded) {
  Grid g;
  g.nx = 10;
  g.ny = 1;
  g.spacing_m = 1;
  std::vector<double> a(10, 1.0), b(10, 1.0);
  std::vector<std::uint8_t> mask(10, 1);
  for (int i = 0; i < 5; ++i) b[i] = NAN;
  for (int i = 5; i < 10; ++i) mask[i] = 0;
  const auto z = zone_overlap(a, b, mask, 0.5);
  EXPECT_EQ(z.points, 0u);
  mask.assign(10, 1);
  const auto w = zone_overlap(a, b, mask, 0.5);
  EXPECT_EQ(w.points, 5u);
  EXPECT_EQ(w.intersection_over_union(), 1.0);
}
