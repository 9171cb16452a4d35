#pragma once
// Using a solved Policy at the measured (off-grid) state, and simulating the horizon forward.
//
// Rule: one-step look-ahead on the interpolated cost-to-go. At step k and measured state x (v, xi, t off
// the grid), every control u of the grid is evaluated with the real model at x (evalTransition /
// socTransition at the measured v and xi) and scored F = c(x, u) + J_{k+1}(f(x, u)) with J_{k+1}
// interpolated exactly as in the backward recursion (signal stops included); the lowest F wins (ties: the
// lowest control index). Why not interpolate the policy: the optimal control is a discontinuous function
// of the state (stop vs go at a signal, gear and fuel-cut switches), and a blend of the neighbours'
// torques can violate the torque, acceleration or speed limits at the actual speed; the look-ahead
// checks every constraint at the actual state and reuses the cost-to-go, which is the smooth object.
// Cost: n_te * n_tb model evaluations per step (690 on the paper grid), negligible beside a solve.
#include <string>
#include <vector>

#include "dp/horizon_problem.hpp"
#include "dp/policy.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

struct Command {
  bool feasible = false;  // false: no control keeps the state feasible (the caller falls back)
  int control = -1;       // control index ie * n_tb + ib, -1 when none
  float t_eng_nm = 0.0f;  // engine torque command (below closed throttle: fuel cut + brakes)
  float t_bsg_nm = 0.0f;
  float expected_cost = 0.0f;  // F of the chosen control
};

// The control at step k (0 .. n_steps-1) for measured state x (x.t_rel_s relative to the horizon start).
Command controlAt(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp, int k, const CarState& x);

// One point per position of the horizon forward simulation.
struct HorizonPoint {
  int k = 0;  // position
  float v_mps = 0.0f;
  float soc = 0.0f;
  float t_rel_s = 0.0f;     // after any wait at position k
  float wait_s = 0.0f;      // time stood at position k's signal
  float fuel_g = 0.0f;      // cumulative from position 0
  float accel_mps2 = 0.0f;  // over the step that ended here
  Command cmd;              // command applied from this position (not set at the last one)
};
struct HorizonTrajectory {
  bool feasible = false;             // every step had a feasible command and every signal was crossed in green
  std::string violation;             // what went wrong first, empty when feasible
  std::vector<HorizonPoint> points;  // n_steps + 1 when feasible
};

// Forward simulation of the horizon from x with controlAt at every step and the model as plant; at a
// signal stop the car waits to the departure node of the policy's time jump. A crossing of a signal
// position while moving must be green at the continuous arrival time (greenAt), else infeasible.
HorizonTrajectory simulateHorizon(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp,
                                  const CarState& x);

}  // namespace eco::dp
