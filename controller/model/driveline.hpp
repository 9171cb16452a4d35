#pragma once
// Automatic transmission seen from the wheels: gear choice by a speed/load shift map, crank speed,
// and torque through gearbox and final drive.
#include "model/vehicle_params.hpp"

namespace eco::model {

ECO_HD float overallRatio(const VehicleParams& p, int gear) { return p.gear_ratio[gear] * p.final_drive_ratio; }

// Upshift line from gear g (0-based) to g+1 at load fraction load (0..1) [m/s].
ECO_HD float upshiftSpeed_mps(const VehicleParams& p, int gear, float load) {
  const float l = load < 0.0f ? 0.0f : (load > 1.0f ? 1.0f : load);
  return p.shift_up_light_mps[gear] + l * (p.shift_up_full_mps[gear] - p.shift_up_light_mps[gear]);
}

// Gear (0-based) that the shift map selects at speed v_mps and load fraction load, with no
// hysteresis: the number of upshift lines below v. The plant adds hysteresis on top of this.
ECO_HD int gearForSpeed(const VehicleParams& p, float v_mps, float load) {
  int g = 0;
  while (g < p.n_gears - 1 && v_mps > upshiftSpeed_mps(p, g, load)) ++g;
  return g;
}

// Turbine (gearbox input) speed [rad/s] for vehicle speed v_mps in gear.
ECO_HD float turbineSpeed_radps(const VehicleParams& p, float v_mps, int gear) {
  return v_mps / p.wheel_radius_m * overallRatio(p, gear);
}

// Crank speed [rad/s] with the converter locked, held at idle below it (the converter slips).
ECO_HD float crankSpeed_radps(const VehicleParams& p, float v_mps, int gear) {
  const float w = turbineSpeed_radps(p, v_mps, gear);
  return w > p.eng_idle_speed_radps ? w : p.eng_idle_speed_radps;
}

// Wheel torque [N m] from gearbox input torque: losses reduce driving torque and, when the wheels
// drive the crank (overrun, regeneration), reduce what reaches the crank.
ECO_HD float wheelTorque_nm(const VehicleParams& p, float input_torque_nm, int gear) {
  const float ratio = overallRatio(p, gear);
  return input_torque_nm >= 0.0f ? input_torque_nm * ratio * p.gearbox_efficiency
                                 : input_torque_nm * ratio / p.gearbox_efficiency;
}

}  // namespace eco::model
