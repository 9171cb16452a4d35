#pragma once
// The DP-MPC's options, declared once: each with its default and its range, added to the command line by
// addOptions (as a SUMO device registers its own), checked by validate, and turned into the controller by
// makeDpMpc. The scenario runner holds one DpMpcConfig, the MPC record (mpc/mpc_record.hpp) writes and reads
// it, and `ecodrive mpc-replay` builds the same controller from it.
#include <boost/program_options/options_description.hpp>
#include <memory>
#include <string>

#include "dp/arrival_target.hpp"
#include "dp/corridor_dp.hpp"
#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "dp/reference_trip.hpp"
#include "dp/time_price.hpp"
#include "model/vehicle_params.hpp"
#include "mpc/dp_mpc.hpp"
#include "mpc/lookahead.hpp"
#include "route/route.hpp"

namespace eco::mpc {

// The speed profile commanded to SUMO accelerates at up to this (SUMO's default passenger car: 2.6 m/s^2), so
// the DP's a_max may not exceed it: a plan the profile cannot follow would be re-aimed at every step.
inline constexpr double kProfileAccelMax_mps2 = 2.5;

struct DpMpcConfig {
  // --- command-line options (addOptions: --backend, --grid, ..., --record-mpc) ---
  std::string backend = "auto";  // auto | cuda | cpu-parallel | cpu-serial
  std::string grid = "paper";    // paper | coarse | NV,NSOC,NT,NTE,NTB
  int horizon_steps = 20;        // N_H
  double dd_m = 10.0;
  double tf_s = 80.0;
  int lookahead_steps = 0;        // look-ahead DP (mpc/lookahead.hpp) over this many steps; 0: off
  double lookahead_tf_s = 240.0;  // its time axis (the SPaT window: all but its last minute)
  bool corridor_dp = true;        // the corridor DP (dp/corridor_dp.hpp) prices every signal ahead
  double corridor_margin_s = 0.0;                                   // its green windows end this much earlier
  double late_cost_per_s = dp::CorridorOptions{}.late_cost_per_s;  // its price of a second late
  double pace_cost_per_s = PaceCost{}.cost_per_s;  // behind a moving leader: a second of growing gap (PaceCost)
  double accel_max_mps2 = dp::kDefaultAccelMax_mps2;               // a_max of the DP
  // The stage cost's weight of fuel vs time; gamma_auto (--gamma auto, the default): calibrated on the route so
  // that the open road's trip takes its minimum time plus time_slack (dp/time_price.hpp, resolveGamma); gamma is
  // then set by resolveGamma, and is the weight a given --gamma sets otherwise.
  bool gamma_auto = true;
  double gamma = dp::kDefaultGamma;
  double time_slack = dp::kDefaultTimeSlack;
  std::string cache_dir;  // route-DP cache ("" = the default)
  // Write every horizon solve to this file (the MPC input and the command it gave), for `ecodrive mpc-replay`.
  std::string record_path;

  // --- set by the program, not options of their own ---
  // The corridor DP's arrival deadline after the first solve's time [s]; 0: none (the command line's
  // --trip-time-budget, whose forms `ecodrive compare` resolves against the baseline's run).
  double trip_time_budget_s = 0.0;
  // Without a budget: the arrival target is the corridor DP's minimum-time trip from the first solve times
  // (1 + arrival_slack) (dp/arrival_target.hpp; --trip-time-budget free-flow[+P%]); negative: no target
  // (--trip-time-budget none, the default: in traffic the minimum-time trip ignores the queues, docs/CONTROLLER.md).
  double arrival_slack = -1.0;
  // The reference trip (dp/reference_trip.hpp) from the first corridor solve: the corridor DP counts no second
  // before its arrival, and each second past its trip times (1 + reference_tolerance) as late
  // (--trip-time-budget reference[+P%]; the default with no traffic); negative: no reference.
  double reference_tolerance = -1.0;
  double resolve_interval_s = 1.0;  // re-solve at most this often while standing (at a signal, behind a car)
  // The safety filter's braking and the yellow rule's a_comf.
  double filter_decel_mps2 = dp::DpSettings{}.yellow_decel_mps2;

  // --gamma's text: auto, or the number (checked by validate); throws std::invalid_argument naming the option.
  void setGamma(const std::string& text);
  // Adds the options above to desc, each bound to its field, with its default and documented range.
  void addOptions(boost::program_options::options_description& desc);
  // Every value finite and in its documented range, the options consistent with each other; throws
  // std::invalid_argument "--OPTION VALUE: expected ..." (a field without an option by its field name).
  void validate() const;
  // The DP's weights and comfort limits from these options (v_min_moving: the DP's own default).
  dp::DpSettings settings() const;
  // The horizon grid's options on this route: its speed axis reaches the route's fastest limit.
  dp::GridOptions gridOptions(const route::Route& route) const;
};

// What the MPC is built for besides its options.
struct DpMpcContext {
  model::VehicleParams vehicle;
  float soc_start = 0.5f;                   // the SoC target of the route DP and the SoC price's nominal
  float soc_correction_efficiency = 0.30f;  // the plant's [accounting] value (dp::socPrice)
  float v_max_mps = 0.0f;                   // the speed grid's top; 0: DpMpcConfig::gridOptions'
  float v_min_moving_mps = dp::DpSettings{}.v_min_moving_mps;  // DpSettings::v_min_moving_mps
};

// The horizon grid makeDpMpc builds for config on route, and the corridor DP's options it gives the corridor DP.
dp::GridSpec horizonGrid(const DpMpcConfig& config, const route::Route& route, const DpMpcContext& context);
dp::CorridorOptions corridorOptions(const DpMpcConfig& config, const DpMpcContext& context);

// With config->gamma_auto: calibrates gamma on route (dp::calibrateTimePrice with the MPC's grid, model and corridor
// options) and clears gamma_auto; returns the calibration (gamma alone when it was given).
dp::TimePrice resolveGamma(DpMpcConfig* config, const route::Route& route, const DpMpcContext& context);

// The DP-MPC of config on route (gamma resolved first, resolveGamma): validates config, builds the grid, loads or solves the route DP (the
// terminal cost), adds the look-ahead or corridor DP. Throws std::invalid_argument / std::runtime_error
// naming what is wrong.
std::unique_ptr<DpMpc> makeDpMpc(const DpMpcConfig& config, const route::Route& route, const DpMpcContext& context);

}  // namespace eco::mpc
