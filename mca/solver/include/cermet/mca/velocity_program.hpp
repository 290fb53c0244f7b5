#pragma once
// A program for the speed of prescribed motions: v(t) = f(t)·v_prescribed, with f made of
// constant pieces (|f| = 1) joined by half-cosine transitions — from rest, at each reversal
// (f → −f) and back to rest. Built from waypoints of the coordinate the motion drives (the grip
// strain of a uniaxial test) visited in turn at a constant rate, so that a test can load, unload
// and reload: docs/theory/plastic-dissipation.md §6.
#include <vector>

namespace cermet::mca {

class VelocityProgram {
 public:
  /// Factor f = from + (to − from)·(1 − cos(π·τ))/2 over [start_s, end_s], τ the fraction of it.
  struct Piece {
    double start_s = 0, end_s = 0;
    double from = 0, to = 0;
  };

  /// Visits `waypoints` in turn, starting from the coordinate 0 at rest, at `rate_per_s` (the
  /// coordinate's rate at |f| = 1), each transition taking `ramp_s`; a reversal's extreme is the
  /// waypoint. Throws std::invalid_argument (a message for the user) when a waypoint repeats the
  /// previous one or a move is shorter than the transitions at its ends need.
  static VelocityProgram from_waypoints(const std::vector<double>& waypoints, double rate_per_s,
                                        double ramp_s);

  double factor(double t_s) const;    ///< f(t); 0 before the start and after the end
  double position(double t_s) const;  ///< the coordinate reached, rate·∫f dt
  double end_time_s() const { return pieces_.empty() ? 0.0 : pieces_.back().end_s; }
  /// When each waypoint is reached (a reversal's extreme, or the end of the last move).
  const std::vector<double>& waypoint_times_s() const { return waypoint_times_s_; }
  const std::vector<double>& waypoints() const { return waypoints_; }
  const std::vector<Piece>& pieces() const { return pieces_; }

 private:
  std::vector<Piece> pieces_;
  std::vector<double> waypoints_, waypoint_times_s_;
  double rate_per_s_ = 0;
};

}  // namespace cermet::mca
