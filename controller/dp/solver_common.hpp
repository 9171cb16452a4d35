#pragma once
// Pieces every backend shares on the host: problem checks, the per-step limits, the terminal layer and
// the policy's final status. A backend's solveInto() is
//
//   checkProblem(grid, p); out->resize(p.grid, p.n_steps); initTerminal(p, out);
//   for k = n_steps-1 .. 0: J_k, mu_k from J_{k+1} (backend specific; same arithmetic everywhere)
//   finishPolicy(p, vp, out);   (cuda: the forward simulation on the device, then applyForwardSummary)
#include <cstdint>

#include "dp/forward_step.hpp"
#include "dp/horizon_problem.hpp"
#include "dp/policy.hpp"
#include "dp/transition.hpp"

namespace eco::dp {

// Throws std::invalid_argument when p does not fit a solver built for grid (any axis differs, or more steps).
void checkProblem(const GridSpec& grid, const HorizonProblem& p);

inline StepLimits stepLimits(const HorizonProblem& p, int k) {
  return stepLimitsAt(p.grade_rad.data(), p.v_min_mps.data(), p.v_max_mps.data(), p.end_feature.data(), p.gamma,
                      p.accel_min_mps2, p.accel_max_mps2, p.snap_fraction, k);
}

// J_N = terminal_cost (the state layout of both is grid.hpp's).
void initTerminal(const HorizonProblem& p, Policy* out);

// Sets out->status, feasible, initial_cost, violation and first_command: kInitialOutOfGrid outside the grid,
// else kOk when the forward simulation of the policy from the initial state (simulateHorizon) meets every
// constraint, else kInfeasible. Reads every J layer (full tables).
void finishPolicy(const HorizonProblem& p, const model::VehicleParams& vp, Policy* out);

// The forward simulation of finishPolicy as a summary (the CUDA backend computes the same on the device).
ForwardSummary forwardSummary(const HorizonProblem& p, const model::VehicleParams& vp, const Policy& pol);

// The Policy's status fields from a summary: the one place both paths turn it into the Policy's fields.
void applyForwardSummary(const ForwardSummary& s, Policy* out);

}  // namespace eco::dp
