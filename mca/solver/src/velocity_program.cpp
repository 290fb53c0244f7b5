#include "cermet/mca/velocity_program.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cermet::mca {

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

/// ∫ of a piece's factor from its start over τ·T (τ ∈ [0, 1]).
double piece_integral(const VelocityProgram::Piece& p, double tau) {
  const double T = p.end_s - p.start_s;
  return T * (p.from * tau + 0.5 * (p.to - p.from) * (tau - std::sin(M_PI * tau) / M_PI));
}

}  // namespace

VelocityProgram VelocityProgram::from_waypoints(const std::vector<double>& waypoints,
                                                double rate_per_s, double ramp_s) {
  if (waypoints.empty()) throw std::invalid_argument("no waypoint");
  if (!(rate_per_s > 0)) throw std::invalid_argument("the rate is not positive");
  VelocityProgram prog;
  prog.waypoints_ = waypoints;
  prog.rate_per_s_ = rate_per_s;
  const std::size_t n = waypoints.size();
  std::vector<double> dir(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double from = k == 0 ? 0.0 : waypoints[k - 1];
    if (waypoints[k] == from)
      throw std::invalid_argument("waypoint " + std::to_string(k + 1) + " (" +
                                  number(waypoints[k]) + ") repeats the point before it");
    dir[k] = waypoints[k] > from ? 1.0 : -1.0;
  }
  // Coordinate covered by each half of a transition: a start or stop ramp T/2, each half of a
  // reversal T/π (f = ±cos(π·τ) over [0, T]: the extreme is at τ = 1/2).
  const double ramp_move = rate_per_s * ramp_s / 2.0, reversal_move = rate_per_s * ramp_s / M_PI;
  const auto reverses_at = [&](std::size_t k) { return k + 1 < n && dir[k + 1] != dir[k]; };
  double t = 0;
  const auto add = [&](double duration, double from, double to) {
    if (duration > 0) prog.pieces_.push_back({t, t + duration, from, to});
    t += duration;
  };
  add(ramp_s, 0.0, dir[0]);
  for (std::size_t k = 0; k < n; ++k) {
    const double from = k == 0 ? 0.0 : waypoints[k - 1];
    const double lead = k == 0 ? ramp_move : (reverses_at(k - 1) ? reversal_move : 0.0);
    const double trail = k + 1 == n ? ramp_move : (reverses_at(k) ? reversal_move : 0.0);
    const double move = std::abs(waypoints[k] - from);
    double steady = move - lead - trail;
    if (steady < -1e-12 * move)
      throw std::invalid_argument("the move from " + number(from) + " to " + number(waypoints[k]) +
                                  " is " + number(move) + ", shorter than its transitions need (" +
                                  number(lead + trail) + " at this rate and ramp time)");
    add(std::max(0.0, steady) / rate_per_s, dir[k], dir[k]);
    if (k + 1 == n) {
      add(ramp_s, dir[k], 0.0);
      prog.waypoint_times_s_.push_back(t);
    } else if (reverses_at(k)) {
      prog.waypoint_times_s_.push_back(t + 0.5 * ramp_s);
      add(ramp_s, dir[k], dir[k + 1]);
    } else {
      prog.waypoint_times_s_.push_back(t);
    }
  }
  return prog;
}

double VelocityProgram::factor(double t_s) const {
  // The first piece that ends after t (pieces are contiguous but for zero-length ones).
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t_s,
                                   [](double t, const Piece& p) { return t < p.end_s; });
  if (it == pieces_.end() || t_s < it->start_s) return 0.0;
  const double T = it->end_s - it->start_s;
  const double s = 0.5 * (1.0 - std::cos(M_PI * (t_s - it->start_s) / T));
  return it->from + (it->to - it->from) * s;
}

double VelocityProgram::position(double t_s) const {
  double x = 0;
  for (const Piece& p : pieces_) {
    if (t_s <= p.start_s) break;
    const double tau = std::min(1.0, (t_s - p.start_s) / (p.end_s - p.start_s));
    x += piece_integral(p, tau);
  }
  return rate_per_s_ * x;
}

}  // namespace cermet::mca
