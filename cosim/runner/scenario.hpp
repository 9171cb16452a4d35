#pragma once
// The scenario runner: one co-simulation run of one controller on one corridor, density and seed, from
// SUMO's start to the ego's arrival, with its outputs in one folder (DIR/CONTROLLER/).
//
// Sequence: resolve the corridor (a built corridor NAME, or a user's PATH.sumocfg) and the demand file of
// the density; settle the ego's id and vType from the scenario's files and merge SUMO's options
// (sumo_start.hpp); start SUMO (libsumo embedded, or libtraci to a running `sumo --remote-port P`); read the
// ego route's geometry (this also checks the route: edges in the network and connected); build the
// controller (for dp-mpc: the DP Route, grid and route DP), so every check of the input runs before the
// warm-up; warm up the background traffic until the ego's departure time (egoDepartTime_s); insert the ego;
// then every SUMO step: measure (ego, leader, signals ahead + SPaT forecast), control, command SUMO, step,
// score the step with the plant (EgoPlant), count events, write a trace row.
//
// Outputs: DIR/CONTROLLER/summary.json (RunSummary, key names below), DIR/CONTROLLER/trace.csv (one row per
// step, streamed, so a failed run keeps what it did), and with sumo_output SUMO's fcd.xml and
// tripinfo.xml. A run that fails (bad input, SUMO failing, the ego never arriving) writes summary.json
// with "complete": false and the error, and runScenario throws ScenarioError after writing it.
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/runner/eco_approach.hpp"
#include "cosim/runner/lane_choice.hpp"
#include "mpc/config.hpp"
#include "plant/energy_balance.hpp"
#include "plant/model_gap.hpp"
#include "plant/plant_types.hpp"

namespace eco::cosim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScenarioConfig {
  std::string corridor = "urban";  // NAME (corridors_dir/NAME/NAME.sumocfg) or PATH ending in .sumocfg
  std::string corridors_dir;       // "" = the build tree's sumo_networks (ECO_CORRIDORS_DIR)
  std::string density = "none";    // none | light | medium | heavy: route file <stem>.<density>.rou.xml
  int seed = 42;
  std::string controller = "baseline";  // baseline | glosa | eco-approach | dp-mpc | oracle
  // Background traffic before the ego enters [s]; NaN: 120 on a built corridor, 0 on a user's scenario.
  double warmup_s = std::numeric_limits<double>::quiet_NaN();
  // The ego's insertion as SUMO's sim time [s]; NaN: the scenario's begin + the warm-up.
  double depart_s = std::numeric_limits<double>::quiet_NaN();
  double step_length_s = 0.0;  // SUMO's step [s]; <= 0: the configuration's (a --sumo-arg --step-length wins)
  std::string ego_id = "ego";           // the inserted vehicle's id
  std::vector<std::string> ego_route;   // edges; else ego_from/ego_to (SUMO routes it); else route 'ego_route'
  std::string ego_from, ego_to;
  std::string ego_type;  // "" = the scenario's vType 'ego', else ecodrive's own (ego_setup.hpp)
  std::string sumo_host = "localhost";
  int sumo_port = 0;                   // > 0: connect with libtraci instead of embedding libsumo
  // With sumo_port 0: "" embeds libsumo where built in, else launches the build's SUMO server (ECO_SUMO_SERVER)
  // over libtraci; a PATH launches that server over libtraci (one fresh server per run).
  std::string sumo_binary;
  double sumo_timeout_s = 60.0;        // with sumo_port: the longest wait for SUMO's answer
  std::vector<std::string> sumo_args;  // --sumo-arg: replace ecodrive's SUMO options, add files (sumo_start.hpp)
  bool sumo_output = false;            // fcd and tripinfo into the output folder
  bool strict = false;                 // SUMO's safe-speed and red-light checks off for the commanded ego
  std::string out_dir;                 // DIR; the run writes DIR/<controller>/; "" = no files
  double max_drive_s = 3600.0;         // the ego must arrive within this after insertion
  double leader_range_m = 150.0;       // sensing range for the leader
  double glosa_range_m = 200.0;        // SUMO GLOSA device range (= the DP horizon N_H * dd)
  bool quiet = false;                  // no progress lines on stderr
  // SPaT (cosim/spat_feed.hpp): write the forecast's messages to spat_record; read them from spat_feed instead
  // of the live controllers (a message older than spat_feed_max_age_s is stale: the signal is unknown).
  std::string spat_record, spat_feed;
  double spat_feed_max_age_s = 1.0;
  EcoApproachOptions eco;  // eco-approach
  LaneChoiceOptions lane_choice;  // the commanded ego's lane changes (dp-mpc, eco-approach)
  mpc::DpMpcConfig mpc;    // dp-mpc and oracle (its options: mpc/config.hpp)
  std::string oracle_signal_log;  // oracle: the signals.csv of a first run (actuated signals' timings); "" none
  std::string vehicle_ini;  // "" = config/vehicle.ini
  float engine_temp_c = plant::PlantState::kWarmEngine;  // the ego's engine at insertion; NaN: warm
};

struct RunSummary {
  std::string controller, corridor, sumocfg, density, backend, error;
  std::string ego_type;       // the vType the ego drove with
  double step_length_s = 0.0;  // SUMO's step length in this run
  double depart_s = 0.0;       // the ego's insertion time (sim time)
  int seed = 0;
  bool strict = false;
  bool complete = false;
  double distance_m = 0.0;
  double fuel_g = 0.0, fuel_l_per_100km = 0.0, mpg = 0.0;
  double fuel_corrected_g = 0.0, fuel_corrected_l_per_100km = 0.0;
  double travel_time_s = 0.0;
  double trip_time_budget_s = 0.0;  // dp-mpc's (DpMpcConfig::trip_time_budget_s); 0: none
  double late_cost_per_s = 0.0;     // dp-mpc's price of a second late (DpMpcConfig::late_cost_per_s)
  // dp-mpc's trip times as its corridor DP priced them (absolute s; NaN, null in JSON: none): the deadline (the
  // budget, the arrival target or the reference trip's + tolerance) and the reference trip's arrival
  double arrival_deadline_s = std::numeric_limits<double>::quiet_NaN();
  double reference_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double gamma = 0.0;               // dp-mpc's and the oracle's time weight (--gamma auto: as calibrated); 0: none
  int stops = 0;
  double soc_start = 0.0, soc_end = 0.0, soc_min = 0.0, soc_max = 0.0;
  bool soc_in_window = true;
  int red_light_violations = 0;
  int yellow_entries = 0;  // the ego entered a junction on yellow (legal; the paper's yellow rule allows it)
  int collisions = 0;      // involving the ego
  int teleports = 0;       // of the ego
  int collisions_all = 0;  // anywhere in the network, as SUMO reports them
  int teleports_all = 0;
  int overrides = 0;  // steps where SUMO applied a speed other than the command
  std::map<std::string, int> override_causes;
  std::map<std::string, int> infeasible_causes;  // ControlOutput::infeasible_cause -> horizons
  int lane_requests = 0;  // lane changes the lane choice asked SUMO for (lane_choice.hpp)
  int filter_steps = 0;  // steps where the controller's own safety filter capped its command
  int infeasible_horizons = 0;
  int incomplete_plans = 0;  // horizons whose plan broke a constraint beyond the first step (first step applied)
  int leader_horizons = 0;   // horizons the leader's predicted motion constrained (dp-mpc)
  int leader_relaxed = 0;    // horizons infeasible with it, solved again without it
  int solves = 0;
  double solver_ms_mean = 0.0, solver_ms_var = 0.0, solver_ms_max = 0.0;
  double engine_correction_max_nm = 0.0;
  double time_demand_not_met_s = 0.0;
  double sim_end_s = 0.0;
  double wall_s = 0.0;
  // Where the wall time went: the drive (the ego's departure to its arrival) in SUMO's calls (the step, the
  // ego's state, leader and signals, the commands), the SPaT forecast (the step's, and the whole span's that the
  // controller asks for, which its steps' time leaves out), the controller's steps (its horizon solves and
  // corridor DP solves within) and the rest (the plant, the trace); before it, SUMO's start, the warm-up and the
  // set-up (wall_s - wall_drive_s).
  double wall_drive_s = 0.0, wall_sumo_s = 0.0, wall_forecast_s = 0.0, wall_controller_s = 0.0;
  double wall_solves_s = 0.0, wall_corridor_dp_s = 0.0;
  int corridor_solves = 0;
  double real_time_factor = 0.0;  // simulated ego drive time / wall time of the whole run
  plant::EnergyBalance balance;   // the plant's energy accounts over the ego's drive
  plant::ModelGap model_gap;      // the plant's fuel against the DP's model along the drive (plant/model_gap.hpp)
};

// Runs one scenario. Throws ScenarioError (after writing summary.json with complete = false when an out
// dir is set) on any failure; the message names the input or the SUMO call and the sim time.
RunSummary runScenario(const ScenarioConfig& config);

// The .sumocfg a corridor name or path stands for (throws ScenarioError naming the path when missing).
std::string resolveSumocfg(const ScenarioConfig& config);

// summary.json text (stable key order; numbers with enough digits to compare runs exactly).
std::string summaryJson(const RunSummary& s);

// Whether the controller commands the ego's speed (dp-mpc, eco-approach) rather than leaving it to SUMO's driver.
bool commandsSpeed(const std::string& controller);

// The default corridors folder of this build (sumo_networks in the build tree).
std::string defaultCorridorsDir();

}  // namespace eco::cosim
