#pragma once
// Spark-ignition engine: torque limits and fuel-rate map with fuel cut on overrun.
#include "model/vehicle_params.hpp"

namespace eco::model {

ECO_HD float engineMaxTorque_nm(const VehicleParams& p, float w_radps) { return lookup(p.eng_max_torque_nm, w_radps); }

ECO_HD float engineClosedThrottleTorque_nm(const VehicleParams& p, float w_radps) {
  return lookup(p.eng_closed_throttle_torque_nm, w_radps);
}

// Fuel rate [g/s] of a running engine at crank speed w_radps delivering brake torque torque_nm.
// At or below the closed-throttle torque the injectors are cut (overrun), above the minimum firing
// speed; below it the engine must stay fired and burns what the map gives at zero torque.
ECO_HD float engineFuelRate_gps(const VehicleParams& p, float w_radps, float torque_nm) {
  const float t_ct = engineClosedThrottleTorque_nm(p, w_radps);
  if (torque_nm <= t_ct && w_radps >= p.eng_min_fire_speed_radps) return 0.0f;
  const float t = torque_nm < 0.0f ? 0.0f : torque_nm;
  const float rate = lookup(p.eng_fuel_rate_gps, w_radps, t);
  return rate > 0.0f ? rate : 0.0f;
}

}  // namespace eco::model
