#include "dp/arrival_target.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace eco::dp {

double minimumTimeArrival_s(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
                            const DpSettings& settings, const CorridorOptions& opt, int station, float v_mps,
                            double t_s, const std::vector<CorridorSignal>& signals) {
  DpSettings time_only = settings;
  time_only.gamma = 0.0f;  // every cost is seconds: the stage's dt and the waits at the lines
  CorridorOptions o = opt;
  o.late_cost_per_s = 0.0f;
  CorridorDp dp(route, horizon_grid, vp, time_only, o);
  dp.solve(station, t_s, signals);
  // J is the remaining time itself; the plan's greedy walk along J can stop at a green's very end, where the
  // interpolation in t rounds the feasible set (dp/corridor_dp.hpp), the value cannot.
  const float remaining_s = dp.value(station, v_mps, t_s);
  if (!(remaining_s < kFeasibleLimit)) {
    throw std::runtime_error("arrival target: route '" + route.name + "' has no way to its end from station " +
                             std::to_string(station) + " at " + std::to_string(v_mps) + " m/s, t = " +
                             std::to_string(t_s) + " s");
  }
  return t_s + remaining_s;
}

double arrivalTarget_s(double t_s, double minimum_arrival_s, double slack) {
  if (!(std::isfinite(slack) && slack >= 0.0)) {
    throw std::invalid_argument("arrival target: slack " + std::to_string(slack) + ": expected a share >= 0");
  }
  if (!(std::isfinite(minimum_arrival_s) && minimum_arrival_s >= t_s)) {
    throw std::invalid_argument("arrival target: minimum arrival " + std::to_string(minimum_arrival_s) +
                                " s: expected a finite time at or after " + std::to_string(t_s) + " s");
  }
  return t_s + (1.0 + slack) * (minimum_arrival_s - t_s);
}

}  // namespace eco::dp
