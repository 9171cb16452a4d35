#include "cosim/runner/lane_choice.hpp"

#include <algorithm>
#include <utility>

#include "mpc/leader_constraint.hpp"

namespace eco::cosim {
namespace {

// The shortest gap to a new lane's leader that leaves room to move in ahead of it: s_0 + T_min v.
double minCutInGap_m(double speed_mps) {
  const mpc::FollowRule rule;
  return rule.standstill_gap_m + rule.min_headway_s * speed_mps;
}

}  // namespace

double LaneChoice::expectedSpeed_mps(const LeaderInfo& leader, const LaneScene& s) const {
  if (s.red_ahead_m <= o_.range_m) return 0.0;
  return leader.present && leader.gap_m <= o_.range_m ? std::min(s.limit_mps, leader.speed_mps) : s.limit_mps;
}

bool LaneChoice::held(const LaneScene& s) const {
  if (!o_.enabled || s.t_s - last_request_s_ < o_.hold_s) return false;
  if (s.speed_mps < o_.min_speed_mps || s.junction_ahead_m < o_.junction_clear_m) return false;
  return expectedSpeed_mps(s.leader, s) < s.limit_mps - o_.held_mps;
}

int LaneChoice::decide(const LaneScene& s) {
  if (!held(s)) return 0;
  int best = 0;
  double u_best = expectedSpeed_mps(s.leader, s) + o_.gain_mps;
  for (const auto& [dir, lane] : {std::pair<int, const NeighborLane*>{1, &s.left}, {-1, &s.right}}) {
    if (!lane->usable) continue;
    if (lane->leader.present && lane->leader.gap_m < std::min(s.leader.gap_m, minCutInGap_m(s.speed_mps))) continue;
    const double u = expectedSpeed_mps(lane->leader, s);
    if (best == 0 ? u >= u_best : u > u_best) {  // the left lane wins a tie (overtaking on the left)
      best = dir;
      u_best = u;
    }
  }
  if (best != 0) last_request_s_ = s.t_s;
  return best;
}

int chooseLane(TrafficSim& sim, const RouteGeometry& geom, double distance_m, const EgoState& ego,
               const LeaderInfo& leader, LaneChoice* choice) {
  LaneScene s;
  s.t_s = sim.time_s();
  s.speed_mps = ego.speed_mps;
  s.limit_mps = geom.speedLimitAt(distance_m);
  s.leader = leader;
  s.junction_ahead_m = geom.distanceToNextLine_m(distance_m);
  if (!choice->held(s)) return 0;  // the neighbours and the signal are read only for a car its leader holds
  const auto signals = sim.signalsAhead(choice->options().range_m);
  if (!signals.empty() && !isGreenState(signals.front().state)) s.red_ahead_m = signals.front().distance_m;
  s.left = sim.neighborLane(1, choice->options().range_m);
  s.right = sim.neighborLane(-1, choice->options().range_m);
  const int dir = choice->decide(s);
  if (dir != 0) sim.changeEgoLane(dir, choice->options().request_s);
  return dir;
}

}  // namespace eco::cosim
