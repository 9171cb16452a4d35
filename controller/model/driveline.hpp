#pragma once
// Automatic transmission seen from the wheels: gear choice by a speed/load shift map, crank speed,
// and torque through gearbox and final drive.
#include "model/engine.hpp"
#include "model/vehicle_params.hpp"

namespace eco::model {

ECO_HD float overallRatio(const VehicleParams& p, int gear) { return p.gear_ratio[gear] * p.final_drive_ratio; }

// Upshift line from gear g (0-based) to g+1 at load fraction load (0..1) [m/s]: the light-load line up
// to the part-load knee shift_load_knee, then linear in load to the full-load line at load 1.
ECO_HD float upshiftSpeed_mps(const VehicleParams& p, int gear, float load) {
  const float x = (load - p.shift_load_knee) / (1.0f - p.shift_load_knee);
  const float l = x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
  return p.shift_up_light_mps[gear] + l * (p.shift_up_full_mps[gear] - p.shift_up_light_mps[gear]);
}

// Gear (0-based) that the shift map selects at speed v_mps and load fraction load (the pedal: wanted wheel
// force / fullLoadWheelForce_n), with no hysteresis: the number of upshift lines below v. The plant adds
// hysteresis on top of this.
ECO_HD int gearForSpeed(const VehicleParams& p, float v_mps, float load) {
  int g = 0;
  while (g < p.n_gears - 1 && v_mps > upshiftSpeed_mps(p, g, load)) ++g;
  return g;
}

// Equivalent mass [kg] at the wheels of the crank-side inertia (engine, converter impeller, BSG rotor
// through the belt: eng_inertia_kgm2) with the converter locked in gear: J (ratio / r)^2. Large in the
// low gears (about 400 kg in first), small in top gear; the energy it stores is lost at each upshift.
ECO_HD float crankInertiaMass_kg(const VehicleParams& p, int gear) {
  const float g = overallRatio(p, gear) / p.wheel_radius_m;
  return p.eng_inertia_kgm2 * g * g;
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

// Wheel torque [N m] from gearbox input torque while the car moves forward: the spin loss (pump,
// open clutches, churning) is a drag at the input; mesh losses reduce driving torque and, when the
// wheels drive the crank (overrun, regeneration), reduce what reaches the crank.
ECO_HD float wheelTorque_nm(const VehicleParams& p, float input_torque_nm, int gear) {
  const float ratio = overallRatio(p, gear);
  const float net_nm = input_torque_nm - p.gearbox_spin_loss_nm;
  return net_nm >= 0.0f ? net_nm * ratio * p.gearbox_efficiency : net_nm * ratio / p.gearbox_efficiency;
}

// Full-load wheel force [N] at speed v_mps: the best over the gears of the engine's WOT torque through gearbox
// and final drive, engine speed held at or above idle (converter slipping below). The shift map's load is the
// wanted wheel force over this, so that it does not depend on the gear engaged (a load measured in the current
// gear would make the map hunt between gears).
ECO_HD float fullLoadWheelForce_n(const VehicleParams& p, float v_mps) {
  float best_n = 0.0f;
  for (int g = 0; g < p.n_gears; ++g) {
    const float w = crankSpeed_radps(p, v_mps, g);
    if (w > p.eng_max_speed_radps) continue;
    const float f_n = wheelTorque_nm(p, engineMaxTorque_nm(p, w), g) / p.wheel_radius_m;
    best_n = f_n > best_n ? f_n : best_n;
  }
  return best_n;
}

// Gear (0-based) the shift map selects at speed v_mps for crank torque crank_nm (engine + belt x BSG; below
// the closed-throttle torque the brakes' share included): its load is the plant's pedal, the wheel force of
// that torque in the light-load gear over the full-load wheel force.
ECO_HD int gearForCrankTorque(const VehicleParams& p, float v_mps, float crank_nm) {
  const int light = gearForSpeed(p, v_mps, 0.0f);
  const float f_full_n = fullLoadWheelForce_n(p, v_mps);
  const float f_n = wheelTorque_nm(p, crank_nm, light) / p.wheel_radius_m;
  return f_full_n > 0.0f ? gearForSpeed(p, v_mps, f_n / f_full_n) : light;
}

// Gearbox input torque [N m] that gives wheel torque wheel_nm: the inverse of wheelTorque_nm.
ECO_HD float inputTorqueForWheel_nm(const VehicleParams& p, float wheel_nm, int gear) {
  const float ratio = overallRatio(p, gear);
  const float net_nm =
      wheel_nm >= 0.0f ? wheel_nm / (ratio * p.gearbox_efficiency) : wheel_nm * p.gearbox_efficiency / ratio;
  return net_nm + p.gearbox_spin_loss_nm;
}

}  // namespace eco::model
