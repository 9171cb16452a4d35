#pragma once
// One spatial step of the DP's vehicle model (paper eq. 6): from speed v_s under controls
// (T_eng, T_bsg) over a distance dd, the speed at the end, the time taken, the fuel burnt and the
// battery terminal power. Gear, torque limits and acceleration are evaluated at the speed at the start of
// the step, as the paper's first kernel does; fuel and BSG power at the crank speed of the step's mean speed
// (docs/CONTROLLER.md, "The DP's model against the plant"). The SoC update needs the SoC and so is applied by
// the caller (batteryCurrent_a).
#include <math.h>

#include "model/battery.hpp"
#include "model/bsg.hpp"
#include "model/driveline.hpp"
#include "model/engine.hpp"
#include "model/road_load.hpp"

namespace eco::model {

struct StepResult {
  float v_next_mps;   // speed at the end of the step
  float dt_s;         // time to cover the step, dd / mean speed
  float fuel_g;       // fuel burnt over the step
  float bat_power_w;  // battery terminal power, BSG plus auxiliary load (> 0 discharge)
  float accel_mps2;   // mean acceleration over the step, (v1^2 - v0^2) / (2 dd)
  int gear;           // 0-based gear used
  bool feasible;      // false: torque limits, engine speed or kinematics violated
};

// t_eng_cmd_nm below the engine's closed-throttle torque means: engine in overrun fuel cut at its
// closed-throttle torque, and the friction brakes add the remainder (expressed at the crank).
// v -> 0: a step may end at v = 0 only where the caller allows a stop (may_stop: a signal or a stop
// sign at the step's end); then a deceleration that would stop the car short of dd is taken as the
// brakes easing off so that it stops exactly at dd. A step cannot start and end at rest: waiting at
// a stop line is the caller's time jump, not a spatial step.
ECO_HD StepResult spatialStep(const VehicleParams& p, float v_mps, float t_eng_cmd_nm, float t_bsg_nm,
                              float grade_rad, float dd_m, bool may_stop) {
  StepResult r;
  r.v_next_mps = 0.0f;
  r.dt_s = 0.0f;
  r.fuel_g = 0.0f;
  r.bat_power_w = 0.0f;
  r.accel_mps2 = 0.0f;
  r.feasible = false;

  // Gear from the shift map at the demanded load, the plant's pedal.
  const int gear = gearForCrankTorque(p, v_mps, t_eng_cmd_nm + t_bsg_nm * p.bsg_belt_ratio);
  const float w_crank = crankSpeed_radps(p, v_mps, gear);
  r.gear = gear;
  if (w_crank > p.eng_max_speed_radps) return r;

  const float t_max = engineMaxTorque_nm(p, w_crank);
  const float t_ct = engineClosedThrottleTorque_nm(p, w_crank);
  if (t_eng_cmd_nm > t_max) return r;
  const bool braking = t_eng_cmd_nm < t_ct;
  const float t_eng = braking ? t_ct : t_eng_cmd_nm;
  const float t_brake_crank = braking ? t_eng_cmd_nm - t_ct : 0.0f;

  const float w_bsg = bsgSpeed_radps(p, w_crank);
  if (t_bsg_nm > bsgMaxTorque_nm(p, w_bsg) || t_bsg_nm < bsgMinTorque_nm(p, w_bsg)) return r;

  const float t_input = t_eng + t_bsg_nm * p.bsg_belt_ratio;
  const float t_wheel = wheelTorque_nm(p, t_input, gear) + t_brake_crank * overallRatio(p, gear);
  const float f_tr = t_wheel / p.wheel_radius_m;
  const float a = (f_tr - roadLoadForce_n(p, v_mps, grade_rad)) / (effectiveMass_kg(p) + crankInertiaMass_kg(p, gear));
  float v1_sq = v_mps * v_mps + 2.0f * dd_m * a;
  if (v1_sq < 0.0f) {
    if (!may_stop) return r;
    v1_sq = 0.0f;
  }
  const float v1 = sqrtf(v1_sq);
  const float v_mean = 0.5f * (v_mps + v1);
  if (v_mean < 1e-3f) return r;

  // The engine and the BSG run at the step's mean speed: their work over the step, torque x crank speed x
  // dd / v_mean, is then the torques' work over dd. At the start speed it would be v_start / v_mean of it (a
  // launch from rest ran at idle speed for its whole step).
  const float w_mean = crankSpeed_radps(p, v_mean, gear);
  if (w_mean > p.eng_max_speed_radps) return r;
  const float t_eng_mean = braking ? engineClosedThrottleTorque_nm(p, w_mean) : t_eng;
  if (t_eng_mean > engineMaxTorque_nm(p, w_mean)) return r;
  const float w_bsg_mean = bsgSpeed_radps(p, w_mean);
  if (t_bsg_nm > bsgMaxTorque_nm(p, w_bsg_mean) || t_bsg_nm < bsgMinTorque_nm(p, w_bsg_mean)) return r;

  r.v_next_mps = v1;
  r.dt_s = dd_m / v_mean;
  r.accel_mps2 = (v1_sq - v_mps * v_mps) / (2.0f * dd_m);
  r.fuel_g = engineFuelRate_gps(p, w_mean, t_eng_mean) * r.dt_s;  // closed throttle when braking: fuel cut
  r.bat_power_w = bsgElectricalPower_w(p, w_bsg_mean, t_bsg_nm) + p.aux_power_w;
  r.feasible = true;
  return r;
}

}  // namespace eco::model
