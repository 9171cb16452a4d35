#pragma once
// The ego's controllers, as the scenario runner calls them once per SUMO step.
//
//  baseline  SUMO's own car-following model drives (no speed command); the plant's rule-based energy
//            management splits the torque.
//  glosa     the same, with SUMO's GLOSA device on the ego (the runner adds --device.glosa.* to SUMO).
//  dp-mpc    the receding-horizon DP (mpc::makeDpMpc, driven by dp_mpc_controller.cpp): re-solved at every
//            station (every dd) and, while standing, every resolve_interval_s; the policy is applied at the measured state; the
//            speed it leads to at the next station becomes a speed profile commanded to SUMO every step
//            (v^2 linear in distance, as the DP's constant-force spatial step), the torques go to the plant.
//            Before the command leaves, a safety filter caps it: the stopping speed behind the leader
//            and before a signal showing red (or a yellow it can stop for). In normal mode SUMO's own checks
//            still apply on top; in strict mode (SUMO's safe-speed and red-light checks off) this filter is
//            what keeps the car safe. A horizon without a feasible solution hands that step to SUMO's
//            driver and the baseline split (counted), still capped by the safety filter.
//  oracle    the full-information optimum (mpc/trip_oracle.hpp): the same DP over the whole trip with the
//            signals' true timings, solved once at insertion, its policy driven like dp-mpc's.
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cosim/route_geometry.hpp"
#include "cosim/runner/ego_plant.hpp"
#include "cosim/spat_forecast.hpp"
#include "cosim/traffic_sim.hpp"
#include "dp/dp_solver.hpp"
#include "mpc/config.hpp"

namespace eco::cosim {

struct ControlInput {
  double t_s = 0.0;
  double dt_s = 0.1;
  double distance_m = 0.0;  // route coordinate of the ego's front
  EgoState ego;
  LeaderInfo leader;
  std::vector<SignalWindows> signals;  // ahead, nearest first, matched to route signal ids
  float soc = 0.5f;                    // the plant's
  // The step's forecast may be shorter than the run's (the horizon DP's span, while only the corridor DP reads
  // the whole one): the windows of `signals` are those of the whole span before signals_until_s (absolute, s),
  // and full_span, where set, gives the same signals in the same order with their windows and phases over the
  // whole span, forecast at its first call of the step. Unset: `signals` holds the whole span.
  double signals_until_s = std::numeric_limits<double>::infinity();
  std::function<const std::vector<SignalWindows>&()> full_span;

  // The signals over the run's whole forecast span.
  const std::vector<SignalWindows>& fullSpan() const { return full_span ? full_span() : signals; }
  // The signals with their windows known before until_s: the step's where they reach it, else the whole span's.
  const std::vector<SignalWindows>& signalsBefore(double until_s) const {
    return until_s < signals_until_s ? signals : fullSpan();
  }
};

struct ControlOutput {
  double speed_cmd_mps = -1.0;        // < 0: SUMO's driver
  std::optional<SplitCommand> split;  // absent: the baseline energy management
  bool solved = false;                // a horizon was solved this step
  double solve_ms = 0.0;
  bool corridor_solved = false;  // the corridor DP was solved this step (dp-mpc), in corridor_ms
  double corridor_ms = 0.0;
  // With corridor_solved: the trip's arrival deadline and reference trip arrival it priced (absolute s; NaN: none)
  double arrival_deadline_s = std::numeric_limits<double>::quiet_NaN();
  double reference_arrival_s = std::numeric_limits<double>::quiet_NaN();
  bool infeasible = false;     // that horizon had no feasible solution (fallback this step)
  // Why, with the next signal of the horizon: "signal_cannot_stop" (the car cannot stop before its line at
  // the DP's comfort deceleration and no green window is reachable), "signal_no_green" (no green window in
  // the time axis), "signal_window" (a green window the horizon's controls cannot meet), or with none:
  // "no_signal", "rejected" (the builder refused the horizon).
  std::string infeasible_cause;
  bool plan_incomplete = false;  // its plan broke a constraint beyond the first step (first step applied)
  bool leader_constrained = false;  // the leader's predicted motion constrained that horizon
  bool leader_relaxed = false;      // that horizon was infeasible with it and solved again without it
  std::string filter;          // "" or what capped the command: "leader", "signal", "eco_approach"
  double v_target_mps = -1.0;  // the DP's speed at the next station (trace)
};

class EgoController {
 public:
  virtual ~EgoController() = default;
  virtual const char* name() const = 0;
  virtual ControlOutput step(const ControlInput& in) = 0;
  // The run arrived: complete and close what the controller writes (dp-mpc's --record-mpc file, with its end
  // line); throws std::runtime_error naming the file when a write failed, so the run is not complete.
  virtual void finish() {}
};

std::unique_ptr<EgoController> makeBaselineController();
std::unique_ptr<EgoController> makeGlosaController();

// Builds the DP-MPC for the route (mpc::makeDpMpc: the Route, the grid, the route DP as terminal cost, loaded
// from the cache or solved now) with the SoC target soc_start; corridor_forecast_s: the span of the bridge's
// forecast (SpatOptions::horizon_s), over which a fixed-time signal's windows are known to the corridor DP.
// Throws std::invalid_argument / std::runtime_error naming what is wrong.
// oracle: when given, the controller is the oracle (mpc/trip_oracle.hpp): at its first step it solves the whole
// trip with every signal's true timings (fixed-time: the programs; actuated: signal_log, the signals.csv of a first
// run, required where an actuated signal lies on the route) and then applies that policy at the measured state
// through the same speed profile and safety filter.
struct OracleOptions {
  std::string signal_log;  // "" none
};
std::unique_ptr<EgoController> makeDpMpcController(const RouteGeometry& geometry, const params::VehicleConfig& cfg,
                                                   const mpc::DpMpcConfig& config, float soc_start,
                                                   double corridor_forecast_s, const OracleOptions* oracle = nullptr);
// mpc::resolveGamma on the ego's route as makeDpMpcController builds it.
dp::TimePrice resolveDpMpcGamma(const RouteGeometry& geometry, const params::VehicleConfig& cfg, float soc_start,
                                mpc::DpMpcConfig* config);

// The stopping speed: the highest speed for the next step from which the car still stops within dist_m
// braking at b_mps2, with SUMO's Euler update (it first moves v dt).
double stoppingSpeed(double dist_m, double b_mps2, double dt_s);

// The safety filter's leader rule, shared by every controller that commands the speed: caps *v_cmd_mps at the
// speed from which the ego still stops behind a leader that brakes as hard as it may, and names the cap "leader"
// in *filter when it binds.
void capForLeader(const LeaderInfo& leader, double b_mps2, double dt_s, double* v_cmd_mps, std::string* filter);

}  // namespace eco::cosim
