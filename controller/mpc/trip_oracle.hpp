#pragma once
// The full-information optimum ("oracle"): the horizon DP of the MPC (paper eq. 7-9: grid (v, xi, t), the
// same transitions, stage cost (gamma mdot_f + (1 - gamma)) dt, the same route-end SoC terminal) run once
// over the whole remaining trip, with every signal's green windows as they really happen. It is the bound
// the receding horizon is measured against: the same plant model, the same cost, no forecast error and no
// horizon cut.
//
// The problem is a HorizonProblem (dp/horizon_problem.hpp) whose "horizon" is the rest of the route:
//   n_steps = last station - start station (750 on urban at dd = 10 m);
//   the speed, SoC and control axes of the horizon grid (paper: 35 x 26 nodes, 23 x 30 controls);
//   the time axis at the horizon grid's step (paper: 2 s), from the solve's time to
//     axis_factor x (the earliest possible arrival at the route's end: every step at the faster of its two
//     limits) + axis_extra_s;
//   at each signal the green windows, relative to the solve's time, from the earliest possible arrival
//     there on: up to kMaxGreenWindows - 1 of them (the last slot is the horizon's departure at the axis'
//     end, problem_builder.cpp), later ones red, as is everything after a signal's known_until_s;
//   the terminal cost at the route's end is the route DP's (SoC neutrality, the same as every horizon's).
// The backward recursion keeps every layer (the policy is used at the measured state at every station,
// dp::controlAt: closed loop, never an open-loop sequence). Memory: (n_steps + 1) x states x 6 bytes, 2.3 GB
// on urban; the solve is minutes on two cores (docs/CONTROLLER.md, "The oracle").
#include <memory>
#include <vector>

#include "dp/corridor_dp.hpp"
#include "dp/dp_solver.hpp"
#include "dp/policy_use.hpp"
#include "dp/route_dp.hpp"
#include "route/route.hpp"

namespace eco::mpc {

struct TripOracleOptions {
  float axis_factor = 2.0f;    // the time axis: this x the earliest possible arrival at the route's end ...
  float axis_extra_s = 60.0f;  // ... plus this
};

class TripOracle {
 public:
  // grid: the horizon grid (its v, SoC and control axes and its time step are used); terminal: the route DP
  // of the same route, grid and settings. Throws std::invalid_argument when terminal does not match.
  TripOracle(const route::Route& route, const dp::GridSpec& grid, const model::VehicleParams& vp,
             const dp::DpSettings& settings, const dp::RouteValue& terminal, dp::Backend backend,
             const TripOracleOptions& options = {});

  // Solves the rest of the trip from `station` at absolute time t_s in state (v_mps, soc), with every route
  // signal after `station` in signals (std::invalid_argument naming the first one missing). Returns the wall
  // time, ms.
  double solve(int station, double t_s, float v_mps, float soc, const std::vector<dp::CorridorSignal>& signals);
  bool solved() const { return solved_; }

  // The policy's control at `station` (>= the solve's station, < the last) for the measured state at absolute
  // time t_s; not feasible where no control keeps the state feasible (outside the time axis among others).
  dp::Command commandAt(int station, double t_s, float v_mps, float soc) const;

  // The optimum's own forward simulation from the solve's state (the model as plant, waits at the lines).
  dp::HorizonTrajectory plan() const;
  // The optimum's cost from the solve's state (J_0 at the initial state, its stage costs and terminal cost).
  float optimalCost() const { return policy_.initial_cost; }
  const dp::HorizonProblem& problem() const { return problem_; }
  // Windows left out because a signal had more than fit (kMaxGreenWindows - 1 from its earliest arrival on).
  int droppedWindows() const { return dropped_windows_; }

 private:
  void buildProblem(int station, double t_s, float v_mps, float soc, const std::vector<dp::CorridorSignal>& signals);

  route::Route route_;
  dp::GridSpec horizon_grid_;
  model::VehicleParams vp_;
  dp::DpSettings settings_;
  const dp::RouteValue& terminal_;
  dp::Backend backend_;
  TripOracleOptions options_;
  dp::HorizonProblem problem_;
  dp::Policy policy_;
  bool solved_ = false;
  int dropped_windows_ = 0;
};

}  // namespace eco::mpc
