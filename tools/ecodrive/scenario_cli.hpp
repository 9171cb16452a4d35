#pragma once
// Options shared by `ecodrive run` and `ecodrive compare` (one options_description for both), and the
// comparison table. Only built with SUMO (ECO_HAS_SUMO).
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cosim/runner/scenario.hpp"

namespace eco::cli {

// The options read as text and parsed by finishScenarioConfig.
struct ScenarioText {
  std::string ego_route;
  std::string trip_time_budget = "auto";
  bool ego_route_given = false;  // --ego-route was given (an empty list is an error)
};

// dp-mpc's trip-time budget: none, seconds, the baseline's travel time plus a share (compare only), the
// arrival target (the corridor DP's minimum-time trip plus a slack: dp/arrival_target.hpp), or the reference
// trip (an ordinary driver's through the same signals plus a tolerance: dp/reference_trip.hpp); auto (the
// default): the reference trip with no traffic, none in traffic (the reference knows the signals, not the
// queues: docs/CONTROLLER.md, "The time price").
struct TripTimeBudget {
  double seconds = 0.0;  // 0: none
  bool from_baseline = false;
  double baseline_share = 0.0;  // budget = baseline travel time x (1 + baseline_share)
  bool from_free_flow = false;
  double free_flow_slack = -1.0;  // < 0: mpc::DpMpcConfig's default slack
  bool automatic = false;         // auto: the reference trip where --density is none, else none
  bool from_reference = false;
  double reference_tolerance = -1.0;  // < 0: dp::kDefaultReferenceTolerance
};
// Parses "auto", "none", "S" (seconds > 0), "baseline[+P%]", "free-flow[+P%]" or "reference[+P%]";
// std::invalid_argument naming the option.
TripTimeBudget parseTripTimeBudget(const std::string& text);

// Adds the scenario options to desc, writing into cfg and text (controller excluded: run and compare differ
// there).
void addScenarioOptions(boost::program_options::options_description& desc, cosim::ScenarioConfig& cfg,
                        ScenarioText& text);
// The options of `ecodrive run`: --controller and the scenario options (one description for the run and for
// the manifest a sweep predicts, run_manifest.hpp).
void addRunOptions(boost::program_options::options_description& desc, cosim::ScenarioConfig& cfg,
                   ScenarioText& text);
// Checks and completes cfg after notify(): splits --ego-route, validates density, ranges and the DP-MPC's
// options (mpc::DpMpcConfig::validate), sets cfg.mpc.trip_time_budget_s from seconds. Returns the trip-time budget as given. Throws
// std::invalid_argument naming the option and what was expected.
TripTimeBudget finishScenarioConfig(cosim::ScenarioConfig& cfg, const ScenarioText& text);

// The table of `ecodrive compare` (metrics as rows, one column per controller), savings vs baseline.
std::string comparisonTable(const std::vector<cosim::RunSummary>& runs);

}  // namespace eco::cli
