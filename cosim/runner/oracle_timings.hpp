#pragma once
// The signal timings the oracle is given where a program does not fix them: an actuated signal's greens as
// they happened in a first run of the same scenario (its signals.csv, signal_log.hpp). An actuated signal
// responds to the cars it detects, the ego included, so a second run that arrives at other times may see other
// greens: these timings are an approximation of the truth, exact only where the ego's arrival does not move
// them. The log of a signal ends where the first run's car passed it; beyond, its last logged cycle repeats (the
// period between its last two green starts, its last green's length), a second approximation: with no traffic an
// actuated signal nobody calls cycles at its minimum greens.
#include <string>
#include <vector>

#include "cosim/route_geometry.hpp"
#include "dp/corridor_dp.hpp"

namespace eco::cosim {

// Reads PATH (signal_id,position_m,t_start_s,t_end_s,state, as SignalLog::write writes it): per route signal of
// g, its green intervals (state G or g) merged, then its last cycle repeated up to repeat_until_s. Throws
// std::runtime_error naming the file and line when it cannot be read, its header differs, a field is not a
// number, or a signal is not on the route.
std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g,
                                                  double repeat_until_s);

}  // namespace eco::cosim
