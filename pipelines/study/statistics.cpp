#include "study/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/students_t.hpp>

namespace cermet::study {

Sample sample_of(const std::vector<double>& values) {
  Sample s;
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / double(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;  // two-pass: exact for the small samples here
  for (double v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / double(s.n - 1));
  return s;
}

double student_t_quantile(double p, double dof) {
  const boost::math::students_t dist(dof);
  return boost::math::quantile(dist, p);
}

Interval mean_interval(const Sample& s, double level) {
  if (s.n < 2 || !std::isfinite(s.mean) || !std::isfinite(s.std)) return {};
  const double t = student_t_quantile(0.5 * (1.0 + level), double(s.n - 1));
  const double h = t * s.std / std::sqrt(double(s.n));
  return {s.mean - h, s.mean + h, true};
}

namespace {

/// Welch-Satterthwaite degrees of freedom of qa + qb, the squared standard errors of two means
/// (s^2 / n each). Both zero: any dof gives a zero-width interval.
double welch_dof(double qa, long na, double qb, long nb) {
  const double q = qa + qb;
  const double den = qa * qa / double(na - 1) + qb * qb / double(nb - 1);
  return den > 0.0 ? q * q / den : double(na + nb - 2);
}

}  // namespace

Interval difference_interval(const Sample& a, const Sample& b, double level) {
  if (a.n < 2 || b.n < 2) return {};
  const double qa = a.std * a.std / double(a.n), qb = b.std * b.std / double(b.n);
  const double d = a.mean - b.mean;
  if (!std::isfinite(d) || !std::isfinite(qa + qb)) return {};
  const double t = student_t_quantile(0.5 * (1.0 + level), welch_dof(qa, a.n, qb, b.n));
  const double h = t * std::sqrt(qa + qb);
  return {d - h, d + h, true};
}

Interval ratio_interval(const Sample& a, const Sample& b, double level) {
  if (a.n < 2 || b.n < 2 || a.mean == 0.0 || b.mean == 0.0 || (a.mean > 0) != (b.mean > 0))
    return {};
  const double ca = a.std / a.mean, cb = b.std / b.mean;  // coefficients of variation
  const double qa = ca * ca / double(a.n), qb = cb * cb / double(b.n);
  const double r = a.mean / b.mean;
  if (!std::isfinite(r) || !std::isfinite(qa + qb)) return {};
  const double t = student_t_quantile(0.5 * (1.0 + level), welch_dof(qa, a.n, qb, b.n));
  const double h = t * std::sqrt(qa + qb);
  return {r * std::exp(-h), r * std::exp(h), true};
}

PairedRatio paired_ratio(const std::vector<double>& a, const std::vector<double>& b, double level) {
  if (a.size() != b.size()) throw std::invalid_argument("paired_ratio: samples of unequal length");
  PairedRatio out;  // value NaN, interval undefined until shown otherwise
  out.n = long(a.size());
  std::vector<double> logs;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double r = a[k] / b[k];
    if (!std::isfinite(a[k]) || !std::isfinite(b[k]) || !(r > 0.0) || !std::isfinite(r))
      return out;  // a zero, a sign change or a missing value: no log ratio
    logs.push_back(std::log(r));
  }
  const Sample s = sample_of(logs);
  if (s.n < 1) return out;  // no common seed
  out.value = std::exp(s.mean);
  const Interval li = mean_interval(s, level);
  if (li.defined) out.interval = {std::exp(li.low), std::exp(li.high), true};
  return out;
}

Interval clipped(Interval i, double low, double high) {
  if (i.defined) i.low = std::max(low, i.low), i.high = std::min(high, i.high);
  return i;
}

Verdict verdict_in_range(const Interval& v, double low, double high) {
  if (!v.defined) return Verdict::not_resolved;
  if (v.low >= low && v.high <= high) return Verdict::reproduced;
  if (v.high < low || v.low > high) return Verdict::not_reproduced;
  return Verdict::not_resolved;
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::not_reproduced:
      return "not reproduced";
    case Verdict::not_resolved:
      return "not resolved";
  }
  return "not resolved";
}

}  // namespace cermet::study
