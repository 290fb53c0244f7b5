// The interface-gradient operator (docs/theory/interface-gradient.md) on synthetic fields whose
// normal derivatives are known in closed form: a circular particle with a linear σ_int ramp
// across a zone of known width, a step, a smooth tanh profile, and a field linear in x and y;
// grid input against scattered (hexagonal lattice) input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "cermet/mixture/interface_gradient.hpp"
#include "cermet/scene/interface_metric.hpp"

namespace cermet::mixture {
namespace {

constexpr double kUm = 1e-6;
constexpr double kPixel = 0.05 * kUm;
constexpr double kCentre = 4.0 * kUm;  // a pixel corner: the rasterised circle is symmetric
constexpr double kRadius = 2.0 * kUm;
constexpr double kZone = 1.0 * kUm;

/// 8 × 8 μm, one particle of radius 2 μm (pixel centres inside), a graded zone 1 μm wide
/// (c linear from 1 to 0) around it, binder beyond.
PhaseMap one_particle_map() {
  PhaseMap map(160, 160, kPixel);
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      const std::size_t k = map.index(i, j);
      const double r = std::hypot(map.x_centre(i) - kCentre, map.y_centre(j) - kCentre);
      if (r < kRadius) {
        map.phase[k] = std::uint8_t(Phase::TiC);
        map.tic_fraction[k] = 1.0f;
      } else if (r < kRadius + kZone) {
        map.phase[k] = std::uint8_t(Phase::Transition);
        map.tic_fraction[k] = float(1.0 - (r - kRadius) / kZone);
      }
      if (r < kRadius + kZone) map.particle_id[k] = 0;
    }
  return map;
}

double radius_of(double x, double y) { return std::hypot(x - kCentre, y - kCentre); }

/// The field at the map's pixel centres (resolution: one pixel).
GridField on_pixel_grid(const PhaseMap& map, const std::function<double(double, double)>& f) {
  GridField g = pixel_centre_grid(map, GradientRegion{});
  g.resolution_m = g.spacing_m;
  g.value.resize(g.size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.value[g.index(i, j)] = f(g.x(i), g.y(j));
  return g;
}

/// The field at the centres of a hexagonal packing of spacing d over the map (the MCA's
/// automata), interpolated onto the pixel grid; resolution d.
GridField on_hex_lattice(const PhaseMap& map, double d,
                         const std::function<double(double, double)>& f) {
  std::vector<double> x, y, v;
  const double row = std::sqrt(3.0) / 2 * d;
  for (int r = 0; (r + 0.5) * row < map.height_m(); ++r)
    for (int c = 0; (c + 0.5 + 0.5 * (r % 2)) * d < map.width_m(); ++c) {
      x.push_back((c + 0.5 + 0.5 * (r % 2)) * d);
      y.push_back((r + 0.5) * row);
      v.push_back(f(x.back(), y.back()));
    }
  return grid_field_from_points(x, y, v, hexagonal_neighbour_distance(d), d,
                                pixel_centre_grid(map, GradientRegion{}));
}

InterfaceGradientSettings settings(double h, double inside, double outside) {
  InterfaceGradientSettings s;
  s.length_scale_m = h;
  s.inside_m = inside;
  s.outside_m = outside;
  s.zone_width_m = kZone;
  return s;
}

std::vector<double> maxima(const InterfaceGradientResult& r) {
  std::vector<double> v;
  for (const auto& p : r.paths) v.push_back(p.max_Pa_per_m);
  return v;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Number of derivative positions of a full path: samples 0..K at step h/m, centres m/2..K−m/2.
int centres(const InterfaceGradientSettings& s) {
  const double step = s.length_scale_m / s.steps_per_length;
  const int K = int(std::floor((s.inside_m + s.zone_width_m + s.outside_m) / step + 1e-9));
  return K - s.steps_per_length + 1;
}

TEST(InterfaceGradient, LinearRampAcrossTheZoneGivesItsSlope) {
  const PhaseMap map = one_particle_map();
  const double sigma_p = 900e6, g = 400e6 / kUm;  // Pa, Pa/m: 400 MPa/μm over the 1 μm zone
  const auto ramp = [&](double x, double y) {
    const double s = std::clamp(radius_of(x, y) - kRadius, 0.0, kZone);
    return sigma_p - g * s;
  };
  // h = 4 pixels; two derivative lengths inside and outside, so that the first and last
  // derivative windows lie in the flat parts whatever the anchor's offset from the true circle
  // (the pixel staircase, ≤ 0.71 pixel).
  const double h = 0.2 * kUm;
  const auto s = settings(h, 2 * h, 2 * h);
  const auto r = interface_gradient(map, on_pixel_grid(map, ramp), s, GradientRegion{});
  // A rasterised circle's pixel edges add up to its L1 perimeter, 8R/Δ = 320 edges.
  ASSERT_EQ(r.anchors, 320u);
  EXPECT_EQ(r.paths.size(), 320u);
  for (const auto& p : r.paths) {
    // Inside the zone |∇σ| = g along the radius. Error sources: the bilinear reading of the
    // cone σ(r), whose tangential curvature g/r gives |e| ≤ (Δ²/8)(g/r) = 1.6e-4 g·μm and
    // a difference error ≤ 2e/h = 1.6e-3 g; the normal's tilt θ from the radius (smoothed
    // pixel indicator, below 2°) lowers the slope by 1 − cos θ < 6e-4. Hence 2.5e-3.
    EXPECT_NEAR(p.max_Pa_per_m / g, 1.0, 2.5e-3)
        << "path at " << p.x_m / kUm << ", " << p.y_m / kUm;
    // The mean of |D_h| is the total change along the path over the derivative positions:
    // Σ_c D_c telescopes to (Σ last m − Σ first m samples)/h = m·g·w/h, flat ends.
    const double mean = g * kZone / (s.length_scale_m / s.steps_per_length * centres(s));
    EXPECT_NEAR(p.mean_Pa_per_m / mean, 1.0, 2.5e-3);
    EXPECT_TRUE(p.full_length);
    EXPECT_TRUE(p.reaches_binder);  // 0.4 μm of binder beyond the 1 μm zone
    // The normal is the radius (within 2°: cos > 0.9994).
    EXPECT_GT((p.nx * (p.x_m - kCentre) + p.ny * (p.y_m - kCentre)) / radius_of(p.x_m, p.y_m),
              0.9994);
  }
}

TEST(InterfaceGradient, StepGivesTheJumpOverTheLength) {
  const PhaseMap map = one_particle_map();
  const double jump = 300e6;
  const auto step = [&](double x, double y) {
    return radius_of(x, y) < kRadius + 0.5 * kZone ? 800e6 : 800e6 - jump;
  };
  // The bilinear reading spreads the step over the nodes around it: along any line at most
  // 2√2 pixels. With h = 4 pixels every path has derivative windows that hold the whole spread
  // with both ends in the flat parts (plateau ≥ 1.17 pixel > the 0.5-pixel sampling step), where
  // D_h = jump/h exactly (weights summing to 1 on equal values: round-off only).
  const double h = 4 * kPixel;
  const auto s = settings(h, h, h);
  const auto r = interface_gradient(map, on_pixel_grid(map, step), s, GradientRegion{});
  ASSERT_EQ(r.paths.size(), 320u);
  const double mean = jump / (s.length_scale_m / s.steps_per_length * centres(s));
  for (const auto& p : r.paths) {
    EXPECT_NEAR(p.max_Pa_per_m * h / jump, 1.0, 1e-12);
    // Same total change as a ramp: the mean does not see how steep the change is (§2.4).
    EXPECT_NEAR(p.mean_Pa_per_m / mean, 1.0, 1e-12);
  }
}

TEST(InterfaceGradient, LinearFieldIsReadExactlyFromGridAndFromScatteredPoints) {
  // σ = a + b·x + c·y: both interpolations (bilinear on the grid, barycentric on the lattice
  // triangles) reproduce it, so |D_h| = |∇σ·n| on every path, to round-off (values ~1e9 Pa,
  // differences over h ~ 1e-7 m: relative 1e-9).
  const PhaseMap map = one_particle_map();
  const double b = 120e6 / kUm, c = -70e6 / kUm;
  const auto linear = [&](double x, double y) { return 500e6 + b * x + c * y; };
  const double d = 0.3 * kUm;
  const auto s = settings(d, d, d);
  for (const GridField& field : {on_pixel_grid(map, linear), on_hex_lattice(map, d, linear)}) {
    const auto r = interface_gradient(map, field, s, GradientRegion{});
    ASSERT_EQ(r.paths.size(), 320u);
    for (const auto& p : r.paths) {
      const double expected = std::abs(b * p.nx + c * p.ny);
      EXPECT_NEAR(p.max_Pa_per_m, expected, 1e-9 * std::hypot(b, c));
      EXPECT_NEAR(p.mean_Pa_per_m, expected, 1e-9 * std::hypot(b, c));
    }
  }
}

TEST(InterfaceGradient, ScatteredAndGridInputAgreeWithinTheInterpolationError) {
  // σ(r) = σ_b + (J/2)(1 − tanh((r − r_m)/λ)), r_m mid-zone, λ = 0.3 μm: the exact largest
  // central difference over h along a radius is J·tanh(h/(2λ))/h.
  const PhaseMap map = one_particle_map();
  const double J = 400e6, lambda = 0.3 * kUm, rm = kRadius + 0.5 * kZone;
  const auto profile = [&](double x, double y) {
    return 500e6 + 0.5 * J * (1 - std::tanh((radius_of(x, y) - rm) / lambda));
  };
  const double d = 0.1 * kUm, h = 0.4 * kUm;
  const auto s = settings(h, h, h);
  const double exact = J * std::tanh(h / (2 * lambda)) / h;
  // Interpolation error bounds, M = max |Hessian| = (J/2)(4/(3√3))/λ² = 0.385 J/λ²:
  //   bilinear on the pixel grid Δ: |e| ≤ M Δ²/4;
  //   lattice triangles (side d, circumradius d/√3): |e| ≤ M d²/6, plus the bilinear re-read;
  // a central difference over h errs by at most 2|e|/h. The discrete path samples (step h/8)
  // may miss the steepest position by h/16, which lowers D_h by at most 0.46 % (computed from
  // the tanh profile at this λ/h).
  const double M = 0.5 * J * 4 / (3 * std::sqrt(3.0)) / (lambda * lambda);
  const double grid_error = 2 * (M * kPixel * kPixel / 4) / h;
  const double lattice_error = 2 * (M * d * d / 6 + M * kPixel * kPixel / 4) / h;
  const double sampling = 0.0046 * exact;
  const auto grid = interface_gradient(map, on_pixel_grid(map, profile), s, GradientRegion{});
  const auto lattice =
      interface_gradient(map, on_hex_lattice(map, d, profile), s, GradientRegion{});
  ASSERT_EQ(grid.paths.size(), 320u);
  ASSERT_EQ(grid.paths.size(), lattice.paths.size());  // same map, same anchors
  const double mg = median(maxima(grid)), ml = median(maxima(lattice));
  EXPECT_NEAR(mg, exact, grid_error + sampling);
  EXPECT_NEAR(ml, exact, lattice_error + sampling);
  EXPECT_NEAR(ml, mg, grid_error + lattice_error);
  // Stated in the theory manual: the bounds are 0.9 % (grid) and 3.4 % (lattice) of the value.
  EXPECT_LT(grid_error / exact, 0.01);
  EXPECT_LT(lattice_error / exact, 0.035);
}

TEST(InterfaceGradient, DerivativeBelowTheResolutionIsRefused) {
  const PhaseMap map = one_particle_map();
  const GridField f = on_hex_lattice(map, 0.3 * kUm, [](double, double) { return 1.0; });
  EXPECT_THROW(interface_gradient(map, f, settings(0.2 * kUm, 0, 0), GradientRegion{}),
               std::invalid_argument);
  EXPECT_NO_THROW(interface_gradient(map, f, settings(0.3 * kUm, 0, 0), GradientRegion{}));
}

TEST(InterfaceGradient, RegionSelectsAnchorsAndEndsPaths) {
  const PhaseMap map = one_particle_map();
  const GridField f = on_pixel_grid(map, [](double x, double) { return 1e9 * x / kUm; });
  const auto s = settings(0.2 * kUm, 0.2 * kUm, 0.2 * kUm);
  const auto all = interface_gradient(map, f, s, GradientRegion{});
  // The left half: the rasterised circle is mirror-symmetric about x = 4 μm, so exactly half of
  // the surface edges.
  GradientRegion left;
  left.x_max_m = kCentre;
  const auto half = interface_gradient(map, f, s, left);
  EXPECT_EQ(2 * half.anchors, all.anchors);
  for (const auto& p : half.paths) EXPECT_LE(p.x_m, kCentre);
  // A disc around the whole particle and its zone leaves nothing.
  GradientRegion none;
  none.excluded.push_back({kCentre, kCentre, kRadius + kZone + kUm});
  EXPECT_EQ(interface_gradient(map, f, s, none).paths.size(), 0u);
  // A disc that cuts through the zone on the right ends the paths that run into it.
  GradientRegion cut;
  cut.excluded.push_back({kCentre + kRadius + 0.5 * kZone + 0.3 * kUm, kCentre, 0.3 * kUm});
  const auto r = interface_gradient(map, f, s, cut);
  std::size_t short_paths = 0;
  for (const auto& p : r.paths) short_paths += p.full_length ? 0 : 1;
  EXPECT_GT(short_paths, 0u);
  EXPECT_EQ(r.paths.size() + r.dropped, r.anchors);
}

TEST(InterfaceGradient, PathsStopAtTheMidlineBetweenParticles) {
  // Two particles of radius 1 μm, 0.6 μm apart (no zones): a path from the left particle
  // towards the right one ends where the right one becomes the nearer — 0.3 μm out (to a pixel),
  // so it never reads the neighbour's surface.
  PhaseMap map(160, 80, kPixel);
  const double cy = 2.0 * kUm, c0 = 2.5 * kUm, c1 = 5.1 * kUm, R = 1.0 * kUm;
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) {
      const double x = map.x_centre(i), y = map.y_centre(j);
      const std::size_t k = map.index(i, j);
      for (const auto& [cx, id] : {std::pair{c0, 0}, std::pair{c1, 1}})
        if (std::hypot(x - cx, y - cy) < R) {
          map.phase[k] = std::uint8_t(Phase::TiC);
          map.tic_fraction[k] = 1.0f;
          map.particle_id[k] = id;
        }
    }
  const GridField f = on_pixel_grid(map, [](double x, double) { return 1e9 * x / kUm; });
  InterfaceGradientSettings s = settings(0.2 * kUm, 0.2 * kUm, 0.5 * kUm);
  const auto r = interface_gradient(map, f, s, GradientRegion{});
  bool towards_neighbour = false;
  for (const auto& p : r.paths) {
    if (p.particle != 0 || p.nx < 0.99) continue;
    towards_neighbour = true;
    EXPECT_FALSE(p.full_length);
    EXPECT_LE(p.length_m, s.inside_m + 0.3 * kUm + 2 * kPixel);
  }
  EXPECT_TRUE(towards_neighbour);
}

TEST(InterfaceGradient, PathsShorterThanTheZoneAreReported) {
  // zone_width set below the map's graded zone: every path ends inside the zone, and says so.
  const PhaseMap map = one_particle_map();
  const GridField f = on_pixel_grid(map, [](double x, double) { return 1e9 * x / kUm; });
  InterfaceGradientSettings s = settings(0.2 * kUm, 0.2 * kUm, 0.2 * kUm);
  s.zone_width_m = 0.3 * kUm;
  const auto r = interface_gradient(map, f, s, GradientRegion{});
  ASSERT_GT(r.paths.size(), 0u);
  for (const auto& p : r.paths) {
    EXPECT_TRUE(p.ends_in_zone);
    EXPECT_FALSE(p.reaches_binder);
  }
  s.zone_width_m = kZone;
  for (const auto& p : interface_gradient(map, f, s, GradientRegion{}).paths) {
    EXPECT_FALSE(p.ends_in_zone);
    EXPECT_TRUE(p.reaches_binder);
  }
}

TEST(InterfaceGradient, BendingRegionIsTheCentralPartAwayFromTheCylinders) {
  scene::Specimen sp;  // 130 × 24 μm
  scene::BendingFixture b;
  scene::InterfaceMetricSettings m;
  const GradientRegion r = scene::bending_metric_region(sp, b, m);
  EXPECT_DOUBLE_EQ(r.x_min_m, 35e-6);
  EXPECT_DOUBLE_EQ(r.x_max_m, 95e-6);
  ASSERT_EQ(r.excluded.size(), 3u);
  EXPECT_TRUE(r.contains(65e-6, 12e-6));
  EXPECT_FALSE(r.contains(65e-6, 23e-6));  // 6 μm below the mandrel axis: within 5 + 3 μm
  EXPECT_TRUE(r.contains(65e-6, 20e-6));   // 9 μm below it
  const auto g = scene::gradient_settings(m, 0.6e-6);
  EXPECT_DOUBLE_EQ(g.inside_m, 0.6e-6);
  EXPECT_DOUBLE_EQ(g.outside_m, 0.6e-6);
  EXPECT_DOUBLE_EQ(g.zone_width_m, 0.8e-6);
}

}  // namespace
}  // namespace cermet::mixture
