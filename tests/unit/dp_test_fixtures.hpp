#pragma once
// What the DP tests share: the default vehicle (loaded once) and the coarse grid on it.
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

}  // namespace eco::dp
