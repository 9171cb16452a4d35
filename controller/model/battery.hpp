#pragma once
// 0th-order equivalent-circuit battery: V = OCV(soc) - R(soc) I, with I > 0 discharging.
#include <math.h>

#include "model/vehicle_params.hpp"

namespace eco::model {

// Current [A] that delivers terminal power power_w (> 0 discharge) at state of charge soc, from
// P = OCV I - R I^2 (the smaller root). Returns false where the power exceeds what the circuit can
// deliver (negative discriminant) or the current exceeds the pack's limits.
ECO_HD bool batteryCurrent_a(const VehicleParams& p, float soc, float power_w, float* current_a) {
  const float ocv = lookup(p.bat_ocv_v, soc);
  const float r = power_w >= 0.0f ? lookup(p.bat_r_discharge_ohm, soc) : lookup(p.bat_r_charge_ohm, soc);
  const float disc = ocv * ocv - 4.0f * r * power_w;
  if (disc < 0.0f) return false;
  // Rationalised root: I = 2P / (OCV + sqrt(disc)), exact and well conditioned at P -> 0.
  const float i = 2.0f * power_w / (ocv + sqrtf(disc));
  *current_a = i;
  return i <= p.bat_max_discharge_a && i >= -p.bat_max_charge_a;
}

// SoC after drawing current_a for dt_s seconds (coulomb counting).
ECO_HD float socAfter(const VehicleParams& p, float soc, float current_a, float dt_s) {
  return soc - current_a * dt_s / p.bat_capacity_as;
}

}  // namespace eco::model
