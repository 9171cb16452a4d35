#pragma once
// What dp-mpc tells its horizon about the car ahead (mpc/leader_constraint.hpp), from the co-simulation's
// measurements: the leader's gap, speed and acceleration, and when a standing leader is expected to start.
#include "cosim/runner/controllers.hpp"
#include "mpc/dp_mpc.hpp"

namespace eco::cosim {

// When a standing leader is expected to start (absolute time): at the start of the green of the signal it
// queues at (the first signal beyond it, its line at most kQueueReach_m ahead of the leader), plus a start-up
// delay per car queued ahead of it; mpc::kLeaderNever_s when it queues at no signal in sight.
double leaderRelease_s(const ControlInput& in);

// The leader for the horizon from the station at station_m (the car's front is in.distance_m - station_m past it).
mpc::MpcInput::Leader leaderInput(const ControlInput& in, double station_m);

// Whether the car, standing, waits for the leader: the leader's constraint does not admit it at next_m (the
// next station) by the time it could get there from rest at accel_max_mps2. cap_mps: the road's limit; span_s:
// the horizon's time axis.
bool leaderHolds(const ControlInput& in, double next_m, double cap_mps, double span_s, double accel_max_mps2);

// The command's share of the horizon's following rule (mpc::FollowRule): caps *v_cmd_mps so that after the
// step the gap is at least s_0 + T_0 v_cmd with the leader at its measured speed,
//   v_cmd <= (gap + v_L dt - s_0) / (T_0 + dt),
// T_0 the rule's headway now (T_h, or the measured one after a cut-in, not below its minimum),
// and names the cap "leader" in *filter when it binds. Between the horizon's stations the plan keeps the gap
// it planned at them (SUMO's car-following model brakes a command that closes in further).
void capForFollowRule(const LeaderInfo& leader, double dt_s, double* v_cmd_mps, std::string* filter);

}  // namespace eco::cosim
