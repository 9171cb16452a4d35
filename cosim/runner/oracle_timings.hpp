#pragma once
// The signal timings the oracle is given where a program does not fix them: an actuated signal's greens as
// they happened in a first run of the same scenario (its signals.csv, signal_log.hpp). An actuated signal
// responds to the cars it detects, the ego included, so a second run that arrives at other times may see other
// greens: these timings are an approximation of the truth, exact only where the ego's arrival does not move
// them. What was not logged (after the first run's car had passed the signal) is unknown to the oracle: red.
#include <string>
#include <vector>

#include "cosim/route_geometry.hpp"
#include "dp/corridor_dp.hpp"

namespace eco::cosim {

// Reads PATH (signal_id,position_m,t_start_s,t_end_s,state, as SignalLog::write writes it): per route signal of
// g, its green intervals (state G or g) merged, known until the end of its last logged interval. Throws
// std::runtime_error naming the file and line when it cannot be read, its header differs, a field is not a
// number, or a signal is not on the route.
std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g);

}  // namespace eco::cosim
