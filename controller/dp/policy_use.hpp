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
// The per-control and per-step arithmetic is dp/forward_step.hpp's, shared with the CUDA forward kernel.
#include <string>
#include <vector>

#include "dp/forward_step.hpp"
#include "dp/horizon_problem.hpp"
#include "dp/policy.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

// The control at step k (0 .. n_steps-1) for measured state x (x.t_rel_s relative to the horizon start).
// Reads J_{k+1} (pol.costAt(k + 1)).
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
  ForwardViolation cause = ForwardViolation::kNone;  // what went wrong first
  int cause_step = -1;               // at which step (-1: none)
  std::string violation;             // violationText(cause, cause_step), empty when feasible
  std::vector<HorizonPoint> points;  // n_steps + 1 when feasible, else up to position cause_step
};

// "crossing in red at position 7": the violation of step k in words (empty for kNone).
std::string violationText(ForwardViolation v, int k);

// Forward simulation of the horizon from x with controlAt at every step and the model as plant; at a
// signal stop the car waits for the next green window (the policy's time jump). A crossing of a signal
// position while moving must be green at the continuous arrival time (greenAtTime), else infeasible.
// Each step is forward_step.hpp's advanceCar.
HorizonTrajectory simulateHorizon(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp,
                                  const CarState& x);

}  // namespace eco::dp
