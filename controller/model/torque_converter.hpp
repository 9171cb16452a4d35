#pragma once
// Quasi-static torque converter (ADVISOR's model): the impeller absorbs T_imp = (w_imp / K(SR))^2 and
// the turbine delivers TR(SR) T_imp, with SR = w_turb / w_imp. Converter inertia and fluid dynamics
// are neglected (their time constants, ~0.1 s, are below the plant step's resolution of the cycle).
// Overrun (turbine faster than impeller) is treated as coupled, SR = 1, TR = 1.
#include "model/vehicle_params.hpp"

namespace eco::model {

ECO_HD float tcSpeedRatio(float w_imp_radps, float w_turb_radps) {
  if (w_imp_radps <= 0.0f) return 1.0f;
  const float sr = w_turb_radps / w_imp_radps;
  return sr < 0.0f ? 0.0f : (sr > 1.0f ? 1.0f : sr);
}

ECO_HD float tcTorqueRatio(const VehicleParams& p, float sr) { return lookup(p.tc_torque_ratio, sr); }

// Torque [N m] the impeller absorbs at impeller speed w_imp_radps with the turbine at w_turb_radps.
ECO_HD float tcImpellerTorque_nm(const VehicleParams& p, float w_imp_radps, float w_turb_radps) {
  const float k = lookup(p.tc_k_factor, tcSpeedRatio(w_imp_radps, w_turb_radps));
  const float x = w_imp_radps / k;
  return x * x;
}

// Turbine torque [N m] delivered at (w_imp, w_turb).
ECO_HD float tcTurbineTorque_nm(const VehicleParams& p, float w_imp_radps, float w_turb_radps) {
  return tcTorqueRatio(p, tcSpeedRatio(w_imp_radps, w_turb_radps)) * tcImpellerTorque_nm(p, w_imp_radps, w_turb_radps);
}

// Impeller speed in [w_lo, w_hi] at which the turbine delivers t_turb_nm, by bisection: turbine
// torque rises monotonically with impeller speed (K falls and TR rises as SR falls). Returns w_lo
// or w_hi where the target lies outside the bracket.
ECO_HD float tcImpellerSpeedForTurbineTorque_radps(const VehicleParams& p, float w_turb_radps, float t_turb_nm,
                                                   float w_lo, float w_hi) {
  if (tcTurbineTorque_nm(p, w_lo, w_turb_radps) >= t_turb_nm) return w_lo;
  if (tcTurbineTorque_nm(p, w_hi, w_turb_radps) <= t_turb_nm) return w_hi;
  for (int it = 0; it < 40; ++it) {
    const float mid = 0.5f * (w_lo + w_hi);
    if (tcTurbineTorque_nm(p, mid, w_turb_radps) < t_turb_nm) {
      w_lo = mid;
    } else {
      w_hi = mid;
    }
  }
  return 0.5f * (w_lo + w_hi);
}

}  // namespace eco::model
