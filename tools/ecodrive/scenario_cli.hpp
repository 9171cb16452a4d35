#pragma once
// Options shared by `ecodrive run` and `ecodrive compare` (one options_description for both), and the
// comparison table. Only built with SUMO (ECO_HAS_SUMO).
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cosim/runner/scenario.hpp"

namespace eco::cli {

// Adds the scenario options to desc, writing into cfg (controller excluded: run and compare differ there).
void addScenarioOptions(boost::program_options::options_description& desc, cosim::ScenarioConfig& cfg,
                        std::string& ego_route_text);
// Checks and completes cfg after notify(): splits --ego-route, validates density, backend, grid, ranges.
// Throws std::invalid_argument naming the option and what was expected.
void finishScenarioConfig(cosim::ScenarioConfig& cfg, const std::string& ego_route_text);

// The table of `ecodrive compare` (metrics as rows, one column per controller), savings vs baseline.
std::string comparisonTable(const std::vector<cosim::RunSummary>& runs);

}  // namespace eco::cli
