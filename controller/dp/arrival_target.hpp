#pragma once
// The trip's default arrival target: the free-flow schedule of the remaining route plus a stated slack.
//
// The free-flow schedule is the corridor DP's own minimum-time trip: the same DP (dp/corridor_dp.hpp: the
// route's speed limits, grades, stop signs, the minimum speed between stop lines, a_max / a_min, every
// signal's green windows in absolute time) with time as its only cost (gamma 0): its value at the car's
// state is the remaining minimum time. That is the time a driver at the limits who takes the greens the signals give would need;
// the target is
//
//   T_target = t_0 + (1 + slack) * (T_min - t_0)
//
// with t_0 the solve's time and T_min the minimum-time arrival at the route's end. Past it the corridor DP
// prices each second late (CorridorOptions::late_cost_per_s); before it, time costs only the stage cost's
// (1 - gamma) * dt (docs/CONTROLLER.md: "Arrival target").
#include <vector>

#include "dp/corridor_dp.hpp"
#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "model/vehicle_params.hpp"
#include "route/route.hpp"

namespace eco::dp {

// The default slack of the arrival target over the free-flow schedule, a share of the trip's minimum time.
constexpr double kDefaultArrivalSlack = 0.10;

// The minimum-time arrival [s, absolute] at the route's end from (station, v_mps, t_s) with these signals:
// t_s plus the time-only corridor DP's value there. The grid, model, settings (but gamma) and options
// are the corridor DP's (CorridorDp's constructor). Throws std::runtime_error naming the route and the state
// when the route's end cannot be reached from it (a red that the car cannot stop for), std::invalid_argument as
// CorridorDp::solve does.
double minimumTimeArrival_s(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
                            const DpSettings& settings, const CorridorOptions& opt, int station, float v_mps,
                            double t_s, const std::vector<CorridorSignal>& signals);

// T_target above; slack a share >= 0 of the minimum trip time (std::invalid_argument otherwise, or when the
// minimum arrival lies before t_s).
double arrivalTarget_s(double t_s, double minimum_arrival_s, double slack);

}  // namespace eco::dp
