#pragma once
// What the plots need to draw a run's signals and stop signs (tools/plot_common.py): the states SUMO showed at
// the ego's link of each route signal while it was within sensing range ahead, as intervals (signals.csv:
// signal_id,position_m,t_start_s,t_end_s,state), and the route's stop lines (stop_signs.csv: stop_id,position_m).
#include <filesystem>
#include <string>
#include <vector>

#include "cosim/route_geometry.hpp"
#include "cosim/spat_forecast.hpp"

namespace eco::cosim {

class SignalLog {
 public:
  // The signals ahead at t_s (matched to the route: route_signal_id set), each state held for dt_s.
  void observe(double t_s, double dt_s, const std::vector<SignalWindows>& ahead, const RouteGeometry& g);
  // Writes dir/signals.csv and dir/stop_signs.csv; throws std::runtime_error naming the file it cannot write.
  void write(const std::filesystem::path& dir, const RouteGeometry& g) const;

 private:
  struct Interval {
    int route_signal_id;
    double t_start_s, t_end_s;
    char state;
  };
  std::vector<Interval> intervals_;
  std::vector<int> open_;  // per route signal: index of its latest interval in intervals_, -1 before the first
};

}  // namespace eco::cosim
