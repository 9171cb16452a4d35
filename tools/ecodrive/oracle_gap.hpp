#pragma once
// Each controller's gap to the oracle (the full-information optimum, mpc/trip_oracle.hpp) in `ecodrive compare`:
// (fuel - oracle) / oracle on the SoC-corrected fuel, in the table and, with --out, in each controller's
// summary.json as "gap_to_oracle" (a fraction). Only built with SUMO (ECO_HAS_SUMO).
#include <string>
#include <vector>

#include "cosim/runner/scenario.hpp"

namespace eco::cli {

// The oracle's complete run among runs; null when there is none.
const cosim::RunSummary* oracleRun(const std::vector<cosim::RunSummary>& runs);

// (r's SoC-corrected fuel - the oracle's) / the oracle's.
double gapToOracle(const cosim::RunSummary& r, const cosim::RunSummary& oracle);

// Adds "gap_to_oracle" to out_dir/<controller>/summary.json of every complete run (written aside and renamed into
// place, as the run writes it) when the oracle's run is complete; nothing otherwise. Throws std::runtime_error
// naming the file it cannot read or write.
void writeGapsToOracle(const std::string& out_dir, const std::vector<cosim::RunSummary>& runs);

}  // namespace eco::cli
