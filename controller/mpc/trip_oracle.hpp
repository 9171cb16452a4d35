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
//   the terminal cost at the route's end is the route DP's (SoC neutrality, the same as every horizon's), plus
//     the trip's end cost over the time axis where dp-mpc's trip has a deadline or a reference arrival
//     (dp::tripEndCost, the corridor DP's end value: the same price of time as dp-mpc's).
// The backward recursion keeps every layer. The car is driven closed loop on that value: at every station a
// horizon DP (the MPC's own, anchored at the car's time) over the true windows with the oracle's J as its
// terminal (forecastAt, setTerminal; mpc/dp_mpc.cpp). The whole trip's time axis is fixed at the solve, so the car sits between
// its nodes, and at a green's end the interpolation between a node that crosses and one that waits loses up to
// half a step: on mixed the policy applied at the measured state (dp::controlAt) planned TL01's yellow and found
// no feasible control on its line. The horizon judges the crossing at the car's own time. Memory: (n_steps + 1)
// x states x 6 bytes, 2.3 GB on urban; the solve is minutes on two cores (docs/CONTROLLER.md, "The oracle").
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
  // dp-mpc's trip times (absolute) and its price of a second late (dp::tripEndCost); none by default
  double arrival_deadline_s = dp::kNoDeadline_s;
  double reference_arrival_s = dp::kNoReference_s;
  float late_cost_per_s = dp::CorridorOptions{}.late_cost_per_s;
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

  // The windows of every route signal as the solve had them (each green with its permissive yellow), as a
  // forecast made at t_now_s over horizon_s.
  route::SpatForecast forecastAt(double t_now_s, double horizon_s) const;
  // Replaces h's terminal cost by the oracle's J at h's end station, interpolated in time at h's nodes (the
  // same v and SoC axes); std::invalid_argument when that station lies outside the solved trip.
  void setTerminal(dp::HorizonProblem* h) const;

  // The optimum's own forward simulation from the solve's state (the model as plant, waits at the lines).
  dp::HorizonTrajectory plan() const;
  // The optimum's cost from the solve's state (J_0 at the initial state, its stage costs and terminal cost).
  float optimalCost() const { return policy_.initial_cost; }
  const dp::HorizonProblem& problem() const { return problem_; }
  const dp::Policy& policy() const { return policy_; }  // every layer of J and mu
  // Windows left out because a signal had more than fit (kMaxGreenWindows - 1 from its earliest arrival on).
  int droppedWindows() const { return dropped_windows_; }

 private:
  void buildProblem(int station, double t_s, float v_mps, float soc, const std::vector<dp::CorridorSignal>& signals);
  void addTripEndCost(double t_s);  // the options' deadline and reference on the terminal layer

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
  std::vector<dp::CorridorSignal> signals_;  // the solve's
};

}  // namespace eco::mpc
