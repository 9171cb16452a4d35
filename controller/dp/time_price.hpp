#pragma once
// A time price calibrated on the route (`--gamma auto`): the stage cost's weight gamma (gamma fuel + (1 - gamma) dt) chosen so that the DP's own
// trip over the open road takes the free-flow time plus a stated slack. The open road is the corridor DP's V_open
// (dp/corridor_dp.hpp: the route's limits, grades and stop signs, every signal open), its trip the one its policy
// drives from rest at the route's start (CorridorDp::openPlanTime_s). With T(gamma) that trip's time (T(0) = T_min,
// every cost a second: the limits and a_max) the calibrated weight is
//
//   gamma* = max { gamma in [0, 1] : T(gamma) <= (1 + slack) T_min }     (bisection, T non-decreasing in gamma)
//
// so that time is worth what keeps the car near the schedule a driver at the limits keeps, on every route
// whatever its limits. It is a price, not a deadline: a car held up by traffic or a red is not asked to win
// the time back (docs/CONTROLLER.md, "The time price").
#include <string>

#include "dp/corridor_dp.hpp"
#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "model/vehicle_params.hpp"
#include "route/route.hpp"

namespace eco::dp {

// The default slack over the open road's minimum time. The open road's schedule is tighter than the baseline's,
// which stops at reds: at 0.10 the calibrated weight holds every built corridor's time within +5 % of the
// baseline's with no traffic (mixed -6.5 %); at 0.05 urban lost 4 points of saving, at 0.15 mixed took the later
// greens of its last signals (+16 %) (docs/CONTROLLER.md, "The time price").
constexpr double kDefaultTimeSlack = 0.10;

struct TimePrice {
  double gamma = 0.0;
  double t_min_s = 0.0;   // T(0)
  double t_open_s = 0.0;  // T(gamma)
};

// gamma* above on this route with the corridor DP's grid, model and options (settings: all but gamma). Throws
// std::invalid_argument for a slack outside [0, 10], std::runtime_error naming the route when the open road has no
// trip from rest.
TimePrice calibrateTimePrice(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
                             const DpSettings& settings, const CorridorOptions& opt, double slack);

// The same, kept in cache_dir (empty: defaultCacheDir(), dp/route_dp.hpp) as time_price_<key>.txt, the key a hash of
// every input: read back where the file is there and whole, else calibrated and written (aside, then renamed; a
// failed write is reported on stderr, not fatal). The calibration builds the corridor DP's open road 14 times (about
// a second of a run's set-up on the GPU machine).
TimePrice loadOrCalibrateTimePrice(const route::Route& route, const GridSpec& horizon_grid,
                                   const model::VehicleParams& vp, const DpSettings& settings,
                                   const CorridorOptions& opt, double slack, const std::string& cache_dir);

}  // namespace eco::dp
