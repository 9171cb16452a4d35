#pragma once
// Parameters of the time-domain plant that are not part of the vehicle model the DP sees: the
// speed-tracking driver, the rule-based baseline energy management and the integration step.
// Filled, with the vehicle, from the same INI file by eco::params::loadConfig.

namespace eco::plant {

// PI speed-tracking driver with feed-forward of the target acceleration (the paper's simulator
// drives its forward plant the same way): a_cmd = a_ff + kp e + ki integral(e), e = v_target - v.
struct DriverParams {
  float kp_per_s;          // proportional gain, (m/s^2) per (m/s)
  float ki_per_s2;         // integral gain, (m/s^2) per (m/s s)
  float integral_limit_m;  // anti-windup clamp on integral(e) [m]
};

// Production-style rule-based torque split of a P0 mild hybrid.
struct EmsParams {
  float soc_target;            // charge-sustaining set point
  float cs_gain_w_per_soc;     // BSG power per unit SoC off target: generate below, assist above [W]
  float cs_max_power_w;        // cap on that charge-sustaining BSG power (either sign) [W]
  float assist_load_fraction;  // assist when crank demand exceeds this fraction of engine WOT torque
  float assist_soc_min;        // no assist below this SoC
  float start_stop_speed_mps;  // engine may stop below this speed while the driver brakes or stands
  float start_stop_soc_min;    // engine kept running below this SoC (it must charge)
};

struct PlantParams {
  float step_s;  // integration step of the time-domain plant; cycles at 1 Hz are sub-stepped to it
  // Fuel equivalent of a battery energy change: dm_fuel = dE_bat / (LHV * this), the efficiency of
  // turning fuel into stored battery energy (engine marginal x BSG x battery) in the SoC correction.
  float soc_correction_efficiency;
};

}  // namespace eco::plant
