#pragma once
// What the DP tests share: the default vehicle (loaded once) and the coarse grid on it.
#include "dp/grid.hpp"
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

}  // namespace eco::dp
