#include "cermet/mca/velocity_program.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cermet::mca {

namespace {

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * x);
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
  std::vector<Step> steps;
  for (double w : waypoints) steps.push_back({Step::Kind::Move, w});
  return from_steps(steps, rate_per_s, ramp_s);
}

VelocityProgram VelocityProgram::from_steps(const std::vector<Step>& steps, double rate_per_s,
                                            double ramp_s, bool start_in_motion) {
  if (!(rate_per_s > 0)) throw std::invalid_argument("the rate is not positive");
  VelocityProgram prog;
  prog.rate_per_s_ = rate_per_s;
  // The moves, and whether each starts from rest / ends at rest (first, last, or next to a hold).
  struct Move {
    double from = 0, to = 0, dir = 0;
    bool rest_before = false, rest_after = false;
    double hold_before_s = 0;  ///< holds between the previous move (or the start) and this one
  };
  std::vector<Move> moves;
  double held_s = 0;
  bool hold_pending = false;
  for (const Step& s : steps) {
    if (s.kind == Step::Kind::Hold) {
      if (!(s.value > 0)) throw std::invalid_argument("a hold is not positive");
      held_s += s.value;
      hold_pending = true;
      continue;
    }
    Move m;
    m.from = moves.empty() ? 0.0 : moves.back().to;
    m.to = s.value;
    m.rest_before = moves.empty() || hold_pending;
    m.hold_before_s = held_s;
    if (!moves.empty() && hold_pending) moves.back().rest_after = true;
    if (m.to == m.from)
      throw std::invalid_argument("waypoint " + std::to_string(moves.size() + 1) +
                                  " repeats the point before it");
    m.dir = m.to > m.from ? 1.0 : -1.0;
    moves.push_back(m);
    prog.waypoints_.push_back(m.to);
    held_s = 0;
    hold_pending = false;
  }
  if (moves.empty()) throw std::invalid_argument("no waypoint");
  moves.back().rest_after = true;
  const double final_hold_s = held_s;
  // Coordinate covered by each half of a transition: a start or stop ramp T/2, each half of a
  // reversal T/π (f = ±cos(π·τ) over [0, T]: the extreme is at τ = 1/2).
  const double ramp_move = rate_per_s * ramp_s / 2.0, reversal_move = rate_per_s * ramp_s / M_PI;
  const std::size_t n = moves.size();
  const auto reverses_at = [&](std::size_t k) {
    return !moves[k].rest_after && k + 1 < n && moves[k + 1].dir != moves[k].dir;
  };
  double t = 0;
  const auto add = [&](double duration, double from, double to) {
    if (duration > 0) prog.pieces_.push_back({t, t + duration, from, to});
    t += duration;
  };
  const auto hold = [&](double duration) {
    if (duration > 0) prog.holds_.push_back({t, t + duration});
    t += duration;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Move& m = moves[k];
    // In motion from t = 0: the first move, with no hold before it, when start_in_motion.
    const bool moving_start = start_in_motion && k == 0 && !(m.hold_before_s > 0);
    if (m.rest_before) {
      hold(m.hold_before_s);
      if (!moving_start) add(ramp_s, 0.0, m.dir);
    }
    const double lead = moving_start    ? 0.0
                        : m.rest_before ? ramp_move
                                        : (reverses_at(k - 1) ? reversal_move : 0.0);
    const double trail = m.rest_after ? ramp_move : (reverses_at(k) ? reversal_move : 0.0);
    const double move = std::abs(m.to - m.from);
    double steady = move - lead - trail;
    if (steady < -1e-12 * move)
      throw std::invalid_argument("the move to waypoint " + std::to_string(k + 1) + " is " +
                                  percent(move / (lead + trail)) +
                                  " of what its transitions need at this speed and ramp time");
    add(std::max(0.0, steady) / rate_per_s, m.dir, m.dir);
    if (m.rest_after) {
      add(ramp_s, m.dir, 0.0);
      prog.waypoint_times_s_.push_back(t);
    } else if (reverses_at(k)) {
      prog.waypoint_times_s_.push_back(t + 0.5 * ramp_s);
      add(ramp_s, m.dir, moves[k + 1].dir);
    } else {
      prog.waypoint_times_s_.push_back(t);
    }
  }
  hold(final_hold_s);
  prog.end_s_ = t;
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
