#pragma once
// Rule-based, production-style energy management of the P0 mild hybrid: the baseline the DP is
// compared against. Given the torque wanted at the crank, it picks engine and BSG torques:
//  - braking / overrun (wanted below the engine's closed-throttle torque): engine in fuel cut at its
//    closed-throttle torque, the BSG regenerates the rest up to its limit (the friction brakes take
//    what remains); no regeneration at or above soc_max;
//  - traction: charge-sustaining BSG power cs_gain (soc - soc_target), generating below the target
//    and assisting above it, capped at cs_max_power_w; assist up to the BSG limit once the demand
//    exceeds assist_load_fraction of WOT (and the SoC is above assist_soc_min); boost above WOT;
//  - start-stop: engine off while the car stands or brakes below start_stop_speed_mps, unless the
//    SoC is below start_stop_soc_min.
// The battery's current limits are applied afterwards by the plant (the same for any split).
#include "model/vehicle_params.hpp"
#include "plant/plant_params.hpp"

namespace eco::plant {

struct EmsSplit {
  float engine_torque_nm;
  float bsg_torque_nm;  // at the BSG shaft
};

// Whether the baseline wants the engine running. wheel_force_wanted_n <= 0 means the driver is off
// the accelerator (coasting or braking).
bool baselineEngineOn(const EmsParams& ems, float v_mps, float wheel_force_wanted_n, float soc);

// Split of crank_wanted_nm (engine + belt_ratio x BSG, at the crank) at crank speed w_radps.
EmsSplit baselineSplit(const model::VehicleParams& p, const EmsParams& ems, float w_radps, float crank_wanted_nm,
                       float soc);

}  // namespace eco::plant
