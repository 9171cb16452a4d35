#pragma once
// Scripted roads shared by the cosim tests.
#include "cosim/scripted_sim.hpp"

namespace eco::cosim::test {

// 1.5 km at 17.9 m/s with a free passing lane and a slow car (5 m long) on lane 0, its front start_m ahead.
inline ScriptedRoad slowCarRoad(double start_m, double speed_mps) {
  ScriptedRoad r;
  r.length_m = 1500.0;
  r.speed_limit_mps = 17.9;
  r.leader = ScriptedLeader{"slow", start_m, speed_mps, 5.0};
  r.passing_lane = true;
  return r;
}

}  // namespace eco::cosim::test
