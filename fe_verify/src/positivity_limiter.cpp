#include "cermet/fe/positivity_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cermet::fe {

namespace {

/// B_j^k(t) = C(k, j) t^j (1 − t)^(k−j).
double bernstein(unsigned k, unsigned j, double t) {
  double binomial = 1;
  for (unsigned m = 1; m <= j; ++m) binomial = binomial * double(k - j + m) / double(m);
  return binomial * std::pow(t, double(j)) * std::pow(1 - t, double(k - j));
}

}  // namespace

PositivityLimiter::PositivityLimiter(unsigned degree,
                                     const std::vector<std::array<double, 2>>& unit_nodes)
    : degree_(degree), count_(unit_nodes.size()) {
  const std::size_t n = count_;
  if (n != std::size_t(degree + 1) * (degree + 1))
    throw std::invalid_argument("PositivityLimiter: (degree + 1)^2 nodes needed");
  // V_ij = β_j(node_i); T = V⁻¹ by Gauss–Jordan elimination with partial pivoting (n ≤ 16).
  std::vector<double> v(n * n), t(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      v[i * n + j] = bernstein(degree, unsigned(j % (degree + 1)), unit_nodes[i][0]) *
                     bernstein(degree, unsigned(j / (degree + 1)), unit_nodes[i][1]);
    t[i * n + i] = 1;
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(v[r * n + c]) > std::abs(v[pivot * n + c])) pivot = r;
    if (std::abs(v[pivot * n + c]) < 1e-12)
      throw std::invalid_argument("PositivityLimiter: the nodes are not unisolvent");
    for (std::size_t k = 0; k < n; ++k) {
      std::swap(v[c * n + k], v[pivot * n + k]);
      std::swap(t[c * n + k], t[pivot * n + k]);
    }
    const double d = v[c * n + c];
    for (std::size_t k = 0; k < n; ++k) v[c * n + k] /= d, t[c * n + k] /= d;
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = v[r * n + c];
      for (std::size_t k = 0; k < n; ++k)
        v[r * n + k] -= f * v[c * n + k], t[r * n + k] -= f * t[c * n + k];
    }
  }
  to_bernstein_ = std::move(t);
}

std::vector<double> PositivityLimiter::bernstein_coefficients(
    const std::vector<double>& nodal_values) const {
  std::vector<double> b(count_, 0.0);
  for (std::size_t j = 0; j < count_; ++j)
    for (std::size_t i = 0; i < count_; ++i)
      b[j] += to_bernstein_[j * count_ + i] * nodal_values[i];
  return b;
}

double PositivityLimiter::value(const std::vector<double>& b, double xi, double eta) const {
  double v = 0;
  for (std::size_t j = 0; j < count_; ++j)
    v += b[j] * bernstein(degree_, unsigned(j % (degree_ + 1)), xi) *
         bernstein(degree_, unsigned(j / (degree_ + 1)), eta);
  return v;
}

double PositivityLimiter::limit(std::vector<double>& nodal_values) const {
  const auto b = bernstein_coefficients(nodal_values);
  // Each β_j integrates to 1/(k + 1)² of the cell: the mean of the coefficients is the cell mean.
  double mean = 0;
  for (const double c : b) mean += c / double(count_);
  const double lowest = *std::min_element(b.begin(), b.end());
  double scale = 0;
  for (const double c : b) scale = std::max(scale, std::abs(c));
  // A coefficient that is zero in exact arithmetic (a polynomial that touches zero on the cell's
  // edge) comes out of the transform as ±1e-16·scale: that is no undershoot.
  if (lowest >= -1e-12 * scale) return 1.0;
  const double theta = mean > 0 ? mean / (mean - lowest) : 0.0;
  // (1 − θ)·mean + θ·v ≥ 0 for v ≥ 0 at the nodes; max() only clears round-off.
  for (double& v : nodal_values) v = std::max(0.0, mean + theta * (v - mean));
  return theta;
}

}  // namespace cermet::fe
