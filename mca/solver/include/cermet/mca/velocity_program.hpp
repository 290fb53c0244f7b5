#pragma once
// A program for the speed of prescribed motions: v(t) = f(t)·v_prescribed, with f made of
// constant pieces (|f| = 1) joined by half-cosine transitions — from rest, at each reversal
// (f → −f) and back to rest — and holds at rest (f = 0). Built from the moves and holds of a load
// program (load_program.hpp): moves to waypoints of the coordinate the motion drives (the grip
// strain of a uniaxial test, the mandrel travel of a bending test) visited in turn at a constant
// rate, so that a test can load, hold, unload, reload and cycle: docs/theory/load-programs.md.
// The program is evaluated once per step (the solver's load factor), not per automaton.
#include <vector>

namespace cermet::mca {

class VelocityProgram {
 public:
  /// Factor f = from + (to − from)·(1 − cos(π·τ))/2 over [start_s, end_s], τ the fraction of it.
  struct Piece {
    double start_s = 0, end_s = 0;
    double from = 0, to = 0;
  };
  /// One entry of a program: move to the coordinate `value`, or hold at rest for `value` seconds.
  struct Step {
    enum class Kind { Move, Hold };
    Kind kind = Kind::Move;
    double value = 0;
  };
  /// A hold: at rest over [start_s, end_s].
  struct Hold {
    double start_s = 0, end_s = 0;
  };

  /// Visits `waypoints` in turn, starting from the coordinate 0 at rest, at `rate_per_s` (the
  /// coordinate's rate at |f| = 1), each transition taking `ramp_s`; a reversal's extreme is the
  /// waypoint. Throws std::invalid_argument (a message for the user) when a waypoint repeats the
  /// previous one or a move is shorter than the transitions at its ends need.
  static VelocityProgram from_waypoints(const std::vector<double>& waypoints, double rate_per_s,
                                        double ramp_s);
  /// As from_waypoints, with holds: the motion comes to rest at the waypoint before a hold (a
  /// stop transition) and starts again after it (a start transition). At least one move.
  /// `start_in_motion`: the first move starts at full speed at t = 0 (no start transition; for
  /// a specimen that starts moving with the load, as bending.start = quasi_static) unless a hold
  /// comes first.
  static VelocityProgram from_steps(const std::vector<Step>& steps, double rate_per_s,
                                    double ramp_s, bool start_in_motion = false);

  double factor(double t_s) const;    ///< f(t); 0 before the start, in holds and after the end
  double position(double t_s) const;  ///< the coordinate reached, rate·∫f dt
  double end_time_s() const { return end_s_; }
  /// When each waypoint is reached (a reversal's extreme, or the end of a move into rest).
  const std::vector<double>& waypoint_times_s() const { return waypoint_times_s_; }
  const std::vector<double>& waypoints() const { return waypoints_; }
  const std::vector<Piece>& pieces() const { return pieces_; }
  const std::vector<Hold>& holds() const { return holds_; }

 private:
  std::vector<Piece> pieces_;
  std::vector<Hold> holds_;
  std::vector<double> waypoints_, waypoint_times_s_;
  double rate_per_s_ = 0, end_s_ = 0;
};

}  // namespace cermet::mca
