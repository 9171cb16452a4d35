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
#include "cosim/spat_forecast.hpp"
#include "dp/corridor_dp.hpp"

namespace eco::cosim {

// Reads PATH (signal_id,position_m,t_start_s,t_end_s,state, as SignalLog::write writes it): per route signal of
// g, its green intervals (state G or g) merged, each one's end moved by its permissive yellow (addYellowEntry,
// yellow_entry_s per route signal; empty: none), then its last cycle repeated up to repeat_until_s. Throws
// std::runtime_error naming the file and line when it cannot be read, its header differs, a field is not a
// number, or a signal is not on the route.
std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g,
                                                  double repeat_until_s,
                                                  const std::vector<double>& yellow_entry_s = {});

// The permissive yellow in the oracle's windows: each green that a yellow of `yellows` (absolute, sorted) follows
// ends entry_s later, within that yellow. With entry_s the entry time at the signal's speed limit
// (v / (2 kYellowEntryDecel_mps2)), at least the one the SPaT forecast gives dp-mpc at its speed then: the oracle
// keeps every crossing dp-mpc may make.
void addYellowEntry(dp::CorridorSignal* s, const std::vector<route::GreenWindow>& yellows, double entry_s);

// The yellow intervals of a SPaT message (phases: the running one first, begun by t_now_s), absolute.
std::vector<route::GreenWindow> yellowIntervals(const std::vector<PhaseEvent>& phases, double t_now_s);

}  // namespace eco::cosim
