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

LinearFit bending_stiffness(const Table& curve, double angle_min_deg, double angle_max_deg) {
  const auto& angle = curve.column("bending_angle_deg");
  const auto& deflection = curve.column("deflection_um");
  const auto& force = curve.column("force_N_per_m");
  std::vector<double> broken(curve.rows(), 0.0);
  for (const char* c : {"broken_binder", "broken_tic", "broken_interface", "broken_transition"})
    if (curve.has(c))
      for (std::size_t k = 0; k < curve.rows(); ++k) broken[k] += curve.column(c)[k];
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

}  // namespace cermet::compare
