#include "cosim/runner/leader_follow.hpp"

#include <algorithm>
#include <cmath>

#include "mpc/leader_constraint.hpp"

namespace eco::cosim {

namespace {

constexpr double kQueueReach_m = 150.0;   // a leader this close to a signal's line may queue at it
constexpr double kJamSpacing_m = 7.5;     // a queued car and its gap (SUMO's default 5 m car, 2.5 m minGap)
constexpr double kStartUpLost_s = 1.0;    // the queue's first car starts this long after the green
constexpr double kStartUpPerCar_s = 1.5;  // each car behind it this much later
constexpr double kStanding_mps = 0.5;

}  // namespace

double leaderRelease_s(const ControlInput& in) {
  const LeaderInfo& l = in.leader;
  for (const SignalWindows& w : in.signals) {
    if (w.distance_m < l.gap_m) continue;  // the leader is past this line
    const double to_line_m = w.distance_m - l.gap_m;
    if (to_line_m > kQueueReach_m) break;
    const auto next = std::find_if(w.green.begin(), w.green.end(),
                                   [&](const eco::route::GreenWindow& g) { return g.end_s > in.t_s; });
    if (next == w.green.end()) return mpc::kLeaderNever_s;
    const double cars_ahead = std::floor(std::max(0.0, to_line_m) / kJamSpacing_m);
    return std::max(in.t_s, next->start_s + kStartUpLost_s + kStartUpPerCar_s * cars_ahead);
  }
  return mpc::kLeaderNever_s;
}

mpc::MpcInput::Leader leaderInput(const ControlInput& in, double station_m) {
  mpc::MpcInput::Leader l;
  if (!in.leader.present) return l;
  l.present = true;
  l.ahead_m = std::max(0.0, in.distance_m - station_m);
  l.gap_m = in.leader.gap_m;
  l.speed_mps = in.leader.speed_mps;
  l.accel_mps2 = in.leader.accel_mps2;
  l.release_s = leaderRelease_s(in);
  return l;
}

bool leaderHolds(const ControlInput& in, double next_m, double cap_mps, double span_s, double accel_max_mps2) {
  if (!in.leader.present || in.ego.speed_mps >= kStanding_mps) return false;
  mpc::LeaderState s;
  s.gap_m = in.leader.gap_m;
  s.speed_mps = in.leader.speed_mps;
  s.accel_mps2 = in.leader.accel_mps2;
  s.speed_cap_mps = std::max(cap_mps, 1.0);
  s.release_s = leaderRelease_s(in) - in.t_s;
  const mpc::LeaderPrediction pred(s, span_s);
  const double x_m = std::max(next_m - in.distance_m, 0.5);
  return mpc::earliestArrival_s(pred, mpc::FollowRule{}, x_m) > std::sqrt(2.0 * x_m / accel_max_mps2);
}

void capForFollowRule(const LeaderInfo& leader, double dt_s, double* v_cmd_mps, std::string* filter) {
  if (!leader.present) return;
  const mpc::FollowRule rule;
  const double headway_s = rule.headway_s(rule.measuredHeadway_s(leader.gap_m, leader.speed_mps), 0.0);
  const double cap =
      std::max(0.0, (leader.gap_m + leader.speed_mps * dt_s - rule.standstill_gap_m) / (headway_s + dt_s));
  if (cap < *v_cmd_mps) {
    *v_cmd_mps = cap;
    *filter = "leader";
  }
}

}  // namespace eco::cosim
