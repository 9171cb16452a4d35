#pragma once
// What the DP tests share: the default vehicle (loaded once) and the coarse grid on it.
#include <random>
#include <string>

#include "dp/grid.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "params/vehicle_config.hpp"

namespace eco::dp {

inline const model::VehicleParams& vehicle() {
  static const model::VehicleParams vp = params::loadVehicle(params::defaultVehicleIni());
  return vp;
}

inline GridSpec coarseGrid() {
  GridOptions opt;
  opt.sizes = kCoarseSizes;
  return makeGrid(opt, vehicle());
}

// The route DP of the bench corridor on grid g, cached in the build tree's test cache.
inline RouteValue benchRouteValue(const BenchScenario& sc, const GridSpec& g, const DpSettings& st) {
  return loadOrSolveRouteDp(sc.route, g, vehicle(), st, sc.soc_start, std::string(ECO_BINARY_DIR) + "/test-cache");
}

// A horizon on the bench corridor from a random station, time (0-100 s), speed (0 to the limit) and SoC (the
// middle 80 % of the window), with the fixed-time forecast of that time.
inline HorizonProblem randomBenchProblem(const BenchScenario& sc, const RouteValue& rv, const GridSpec& g,
                                         const DpSettings& st, std::mt19937* rng) {
  const model::VehicleParams& vp = vehicle();
  std::uniform_int_distribution<int> station(0, sc.route.stations() - 3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int s = station(*rng);
  const double t_now = 100.0 * u(*rng);
  const CarState x{u(*rng) * sc.route.v_max_mps[s],
                   vp.soc_min + (0.1f + 0.8f * u(*rng)) * (vp.soc_max - vp.soc_min), 0.0f};
  HorizonProblem p;
  buildHorizonProblem(sc.route, s, t_now, forecastFixedTime(sc.route, sc.signals, s, t_now, x.v_mps, g.tf_s(), st),
                      rv, g, st, x, &p);
  return p;
}

}  // namespace eco::dp
