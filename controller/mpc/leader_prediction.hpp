#pragma once
// The car ahead's predicted motion over a horizon (docs/CONTROLLER.md, "Following a leader"), from what the
// car measures now: the leader's rear is gap_m ahead of the car's front, at speed v_0 with acceleration a_0.
//
//   a_L(t) = a_0 exp(-t / tau)                     the measured acceleration decays: the leader settles
//   v_L(t) = clamp(v_L(t - h) + a_L(t) h, 0, v_cap) at the speed it is heading for (never backwards, never
//                                                  above the road's limit), integrated in steps h
//   a stopped leader (v_L = 0) stays stopped until release_s (the start of the green of the signal it
//   queues at, plus a start-up delay per car ahead of it; never without one), then pulls away at a_restart.
//
// timeAt(y) inverts it: the first time the leader's rear is y metres ahead of where the car's front is now
// (before t = 0, for y below gap_m, the measured speed extrapolated backwards).
#include <vector>

namespace eco::mpc {

inline constexpr double kLeaderNever_s = 1.0e9;  // "not within the prediction's span"
// The slowest speed timeAt extrapolates backwards with (a position the leader has passed): a leader slower than
// this is standing.
inline constexpr double kBackwardSpeed_mps = 0.1;

struct LeaderState {
  double gap_m = 0.0;                  // the leader's rear ahead of the car's front, now
  double speed_mps = 0.0;              // v_0
  double accel_mps2 = 0.0;             // a_0
  double speed_cap_mps = 20.0;         // v_cap: the road's limit ahead
  double release_s = kLeaderNever_s;   // when a stopped leader starts again, relative to now
};

struct LeaderModel {
  double accel_decay_s = 2.0;       // tau
  double restart_accel_mps2 = 1.5;  // a_restart: a queue pulls away slower than SUMO's accel limit (2.6)
  double step_s = 0.1;              // h
};

class LeaderPrediction {
 public:
  // The motion over [0, span_s]; throws std::invalid_argument for a span, a cap or a model out of range.
  LeaderPrediction(const LeaderState& state, double span_s, const LeaderModel& model = {});
  double position_m(double t_s) const;  // the rear's distance ahead of the car's front at t = 0
  double speed_mps(double t_s) const;
  double timeAt(double y_m) const;  // first t with position_m(t) >= y_m; kLeaderNever_s beyond the span
  double gap_m() const { return state_.gap_m; }

 private:
  LeaderState state_;
  double step_s_;
  std::vector<double> pos_m_;  // at t = i * step_s_
  std::vector<double> v_mps_;
};

}  // namespace eco::mpc
