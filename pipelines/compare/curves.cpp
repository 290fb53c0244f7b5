#include "compare/curves.hpp"

#include <algorithm>
#include <cmath>

namespace cermet::compare {

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<bool>& use) {
  LinearFit f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  f.x_min = 1e300;
  f.x_max = -1e300;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!use[k] || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k], n += 1;
    f.x_min = std::min(f.x_min, x[k]);
    f.x_max = std::max(f.x_max, x[k]);
  }
  f.points = std::size_t(n);
  const double det = n * sxx - sx * sx;
  if (n < 2 || det <= 0) {
    f.x_min = f.x_max = 0;
    return f;
  }
  f.slope = (n * sxy - sx * sy) / det;
  f.intercept = (sy - f.slope * sx) / n;
  return f;
}

namespace {
/// Broken bonds of every pair type per row (0 where the solver breaks none: the FE's curve).
std::vector<double> broken_bonds(const Table& curve) {
  std::vector<double> broken(curve.rows(), 0.0);
  for (const char* c : {"broken_binder", "broken_tic", "broken_interface", "broken_transition"})
    if (curve.has(c))
      for (std::size_t k = 0; k < curve.rows(); ++k) broken[k] += curve.column(c)[k];
  return broken;
}
}  // namespace

LinearFit bending_stiffness(const Table& curve, double angle_min_deg, double angle_max_deg) {
  const auto& angle = curve.column("bending_angle_deg");
  const auto& deflection = curve.column("deflection_um");
  const auto& force = curve.column("force_N_per_m");
  const std::vector<double> broken = broken_bonds(curve);
  std::vector<bool> use(curve.rows(), false);
  for (std::size_t k = 0; k < curve.rows(); ++k) {
    if (broken[k] > 0) break;  // the first break ends the initial branch
    use[k] = angle[k] >= angle_min_deg && angle[k] <= angle_max_deg;
  }
  return fit_line(deflection, force, use);
}

LinearFit hardening_slope(const std::vector<double>& strain, const std::vector<double>& stress,
                          double from_strain) {
  std::vector<bool> use(strain.size());
  std::vector<double> e(strain.size()), s(stress.size());
  for (std::size_t k = 0; k < strain.size(); ++k) {
    // Compression gives the same slope in magnitude: fit |σ| against |ε|.
    e[k] = std::abs(strain[k]);
    s[k] = std::abs(stress[k]);
    use[k] = e[k] >= from_strain * (1.0 - 1e-12);
  }
  return fit_line(e, s, use);
}

nlohmann::json to_json(const LinearFit& f, const std::string& slope_unit) {
  return {{"slope_" + slope_unit, f.slope},
          {"intercept", f.intercept},
          {"points", f.points},
          {"x_range", {f.x_min, f.x_max}}};
}

double interpolate(const Curve& c, double x) {
  if (c.x.empty() || !(x >= c.x.front()) || !(x <= c.x.back())) return NAN;
  const auto hi = std::lower_bound(c.x.begin(), c.x.end(), x);
  const std::size_t k = std::size_t(hi - c.x.begin());
  if (k == 0) return c.y[0];
  const double x0 = c.x[k - 1], x1 = c.x[k];
  const double t = x1 > x0 ? (x - x0) / (x1 - x0) : 1.0;
  return c.y[k - 1] + t * (c.y[k] - c.y[k - 1]);
}

CurveDifference compare_curves(const Curve& a, const Curve& b, double x_min, double x_max,
                               int samples) {
  CurveDifference d;
  d.x_end = x_max;
  d.a_end = interpolate(a, x_max);
  d.b_end = interpolate(b, x_max);
  if (std::isfinite(d.a_end) && std::isfinite(d.b_end) && d.b_end != 0)
    d.relative_difference_end = (d.a_end - d.b_end) / d.b_end;
  double worst = 0;
  int used = 0;
  for (int k = 0; k < samples && std::isfinite(d.relative_difference_end); ++k) {
    const double x = x_min + (x_max - x_min) * k / std::max(1, samples - 1);
    const double ya = interpolate(a, x), yb = interpolate(b, x);
    if (!std::isfinite(ya) || !std::isfinite(yb)) continue;
    worst = std::max(worst, std::abs(ya - yb) / std::abs(d.b_end));
    ++used;
  }
  d.samples = used;
  if (used > 0) d.max_difference_over_end = worst;
  return d;
}

Curve force_angle_curve(const Table& curve) {
  const auto& angle = curve.column("bending_angle_deg");
  const auto& force = curve.column("force_N_per_m");
  const std::vector<double> broken = broken_bonds(curve);
  Curve c;
  for (std::size_t k = 0; k < curve.rows(); ++k) {
    if (broken[k] > 0) break;
    if (!std::isfinite(angle[k]) || !std::isfinite(force[k])) continue;
    if (!c.x.empty() && angle[k] <= c.x.back()) continue;  // keep x strictly increasing
    c.x.push_back(angle[k]);
    c.y.push_back(force[k]);
  }
  return c;
}

}  // namespace cermet::compare
