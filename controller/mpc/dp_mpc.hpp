#pragma once
// Receding-horizon DP controller (paper section III): at every station (every dd) re-solve the horizon
// problem from the measured state with the latest SPaT forecast, apply the policy at the measured state
// (dp::controlAt, never an open-loop sequence), and move on.
//
// DpMpc is the per-step API the co-simulation calls (state in, command out). runRecedingHorizon() is the
// full-route run without SUMO: fixed-time signals, the model (spatialStep + battery) as the plant, stops
// at red signals waiting for the true green (continuous time), the run the CUDA issue compares across
// backends.
#include <memory>
#include <string>
#include <vector>

#include "dp/corridor_dp.hpp"
#include "dp/dp_solver.hpp"
#include "dp/policy_use.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "mpc/leader_constraint.hpp"
#include "mpc/lookahead.hpp"
#include "mpc/trip_oracle.hpp"
#include "route/route.hpp"

namespace eco::mpc {

struct MpcInput {
  int station = 0;           // route station the car is at, 0 .. stations-2 (the MPC runs once per station)
  double t_s = 0.0;          // absolute time
  float v_mps = 0.0f;        // measured speed
  float soc = 0.5f;          // measured SoC
  route::SpatForecast spat;  // forecast at t_s covering the signals of the next horizon
  // The corridor DP's part of the terminal cost (when the MPC has one): off while a leader sets the pace (its
  // plan is for a free road, its timing would be wrong behind a queue).
  bool use_corridor = true;
  // The car ahead (mpc/leader_constraint.hpp), when present: its measured state, the car's front ahead_m past
  // the station, and release_s, the absolute time a standing leader is expected to start (kLeaderNever_s:
  // not expected within the horizon).
  struct Leader {
    bool present = false;
    double ahead_m = 0.0;
    double gap_m = 0.0, speed_mps = 0.0, accel_mps2 = 0.0;
    double release_s = kLeaderNever_s;
  } leader;
};

struct MpcOutput {
  dp::Command cmd;  // torques to apply over the next dd (cmd.feasible false: no feasible control at the state)
  // The policy's forward simulation broke a constraint beyond the first step (status kInfeasible, violation
  // says which) while the first step itself is feasible: cmd is that step, the receding horizon re-plans at
  // the next station. A grid-rounding artefact mostly (the simulation runs at the continuous state).
  bool plan_incomplete = false;
  dp::SolveStatus status = dp::SolveStatus::kInfeasible;
  double solve_ms = 0.0;      // wall time of the horizon solve (the look-ahead's included)
  float v_target_mps = 0.0f;  // speed at the next station the command leads to (model prediction)
  std::string violation;      // status kInfeasible: the constraint the policy broke first
  int leader_positions = 0;   // horizon positions the leader constrained (0 when relaxed)
  // The horizon was infeasible with the leader's constraint and was solved again without it (SUMO's safe
  // speed and the command's cap for the leader stay the guards).
  bool leader_relaxed = false;
};

class DpMpc {
 public:
  // terminal: the route DP (loadOrSolveRouteDp) for the same route, grid and settings. lookahead: when
  // given, the look-ahead DP (mpc/lookahead.hpp) adds its time-dependent part to the terminal cost of every
  // horizon. corridor: when given, the corridor DP (dp/corridor_dp.hpp) does, once solveCorridor() has run
  // (not both: std::invalid_argument).
  DpMpc(const route::Route& route, const dp::GridSpec& grid, const model::VehicleParams& vp,
        const dp::DpSettings& settings, dp::RouteValue terminal, dp::Backend backend,
        const LookaheadOptions* lookahead = nullptr, const dp::CorridorOptions* corridor = nullptr);
  MpcOutput step(const MpcInput& in);
  // The price of falling behind a moving leader (mpc/leader_constraint.hpp, PaceCost); its default unless set.
  void setPaceCost(const PaceCost& pace) { pace_ = pace; }
  // (Re-)solves the corridor DP from (station, t_s) with these signal windows, the trip's arrival deadline and
  // its reference arrival (dp::CorridorDp::solve); returns its wall time, ms.
  double solveCorridor(int station, double t_s, const std::vector<dp::CorridorSignal>& signals,
                       double arrival_deadline_s = dp::kNoDeadline_s,
                       double reference_arrival_s = dp::kNoReference_s);
  // The minimum-time arrival at the route's end from (station, v_mps, t_s) under these signals
  // (dp::minimumTimeArrival_s on the corridor DP's grid and options). Requires the corridor DP.
  double minimumTimeArrival_s(int station, float v_mps, double t_s,
                              const std::vector<dp::CorridorSignal>& signals) const;
  const dp::CorridorDp* corridor() const { return corridor_.get(); }
  // The oracle (mpc/trip_oracle.hpp): solves the whole rest of the trip once from (station, t_s, v, soc) with
  // the signals' true timings; from then on step() applies that policy at the measured state and solves no
  // horizon. Returns its wall time, ms.
  double solveTrip(int station, double t_s, float v_mps, float soc, const std::vector<dp::CorridorSignal>& signals,
                   const TripOracleOptions& options = {});
  const TripOracle* trip() const { return trip_.get(); }
  // The span a forecast given to step() must cover: the horizon's t_f, or the look-ahead's when longer.
  float forecastHorizon_s() const;
  const dp::GridSpec& grid() const { return grid_; }
  const dp::DpSettings& settings() const { return settings_; }
  const dp::HorizonProblem& lastProblem() const { return problem_; }
  const dp::Policy& lastPolicy() const { return policy_; }
  dp::Backend backend() const { return solver_->backend(); }

 private:
  route::Route route_;
  dp::GridSpec grid_;
  model::VehicleParams vp_;
  dp::DpSettings settings_;
  dp::RouteValue terminal_;
  std::unique_ptr<dp::DpSolver> solver_;
  std::unique_ptr<Lookahead> lookahead_;
  std::unique_ptr<dp::CorridorDp> corridor_;
  dp::CorridorOptions corridor_options_;
  std::unique_ptr<TripOracle> trip_;
  PaceCost pace_;
  dp::HorizonProblem problem_;
  dp::Policy policy_;

  // Builds the horizon problem of `in` (with the leader's constraint when follow_leader) into problem_.
  void buildProblem(const MpcInput& in, bool follow_leader, MpcOutput* out);
};

// One station of the run.
struct RunPoint {
  int station = 0;
  double t_s = 0.0;  // on arrival (after any wait at a signal there)
  float v_mps = 0.0f;
  float soc = 0.0f;
  double fuel_g = 0.0;                     // cumulative
  double wait_s = 0.0;                     // stood at this station
  float t_eng_nm = 0.0f, t_bsg_nm = 0.0f;  // command applied from here
  double solve_ms = 0.0;
  bool feasible = true;  // the horizon from here was feasible
};
struct RunResult {
  std::vector<RunPoint> points;
  double fuel_g = 0.0;
  double travel_time_s = 0.0;
  float soc_end = 0.0f;
  int stops = 0;
  int red_violations = 0;    // crossings of a signal in red (must be 0)
  int infeasible_steps = 0;  // horizons reported infeasible (fallback command applied)
  double solve_ms_mean = 0.0, solve_ms_max = 0.0;
};

// Drives the whole route from rest at station 0 with SoC soc_start. Fallback when a horizon is infeasible:
// the strongest braking that the model allows (fuel cut, full regeneration), counted in infeasible_steps.
// With a corridor DP, it is solved once at the start from the fixed-time programs (exact for the whole trip).
// With oracle, the car is driven by the oracle instead (DpMpc::solveTrip from the start, the same programs), so
// that the two are scored by the same model plant.
RunResult runRecedingHorizon(const route::Route& route, const std::vector<route::FixedTimeSignal>& signals,
                             const dp::GridSpec& grid, const model::VehicleParams& vp, const dp::DpSettings& settings,
                             const dp::RouteValue& terminal, float soc_start, dp::Backend backend,
                             const LookaheadOptions* lookahead = nullptr, const dp::CorridorOptions* corridor = nullptr,
                             const TripOracleOptions* oracle = nullptr);

}  // namespace eco::mpc
