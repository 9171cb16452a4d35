#pragma once
// Belt starter-generator (P0): torque limits and electrical power from its efficiency map.
#include "model/vehicle_params.hpp"

namespace eco::model {

ECO_HD float bsgSpeed_radps(const VehicleParams& p, float crank_radps) { return crank_radps * p.bsg_belt_ratio; }

ECO_HD float bsgMaxTorque_nm(const VehicleParams& p, float bsg_radps) { return lookup(p.bsg_max_torque_nm, bsg_radps); }
ECO_HD float bsgMinTorque_nm(const VehicleParams& p, float bsg_radps) { return lookup(p.bsg_min_torque_nm, bsg_radps); }

// Electrical power [W] the BSG draws from the 48 V bus (> 0 motoring, < 0 generating) for shaft
// torque torque_nm at shaft speed bsg_radps. Motoring: P_el = P_mech / eta; generating: P_el = P_mech * eta.
ECO_HD float bsgElectricalPower_w(const VehicleParams& p, float bsg_radps, float torque_nm) {
  const float p_mech_w = torque_nm * bsg_radps;
  float eta = lookup(p.bsg_efficiency, bsg_radps, torque_nm);
  if (eta < 0.05f) eta = 0.05f;
  return p_mech_w >= 0.0f ? p_mech_w / eta : p_mech_w * eta;
}

}  // namespace eco::model
