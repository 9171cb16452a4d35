#pragma once
// Forward-looking time-domain plant of the 48 V P0 mild hybrid: road load, shift schedule with
// hysteresis, torque converter (quasi-static slip below lock-up), engine with fuel cut and
// start-stop, BSG, battery, auxiliary load. It evaluates the very model functions the DP uses
// (controller/model/, ECO_HD), so the DP and the plant cannot disagree on the physics they share.
//
// One step (see plant_types.hpp):
//  1. wanted wheel force F = M_eff a + F_road(v, grade); pedal = F / full-load force at v;
//  2. gear from the shift map at (v, pedal), with hysteresis;
//  3. engine on/off (baseline start-stop, or the request); a restart costs eng_restart_fuel_g and
//     the cranking energy 1/2 J w_idle^2 from the battery through the BSG;
//  4. crank operating point: locked converter above tc_lockup_speed_mps (w_eng = w_turbine), else
//     the converter slips: the impeller speed is solved so that the turbine gives the wanted torque
//     (or what the engine and BSG can give); at rest with the driver braking, neutral idle;
//  5. torque split (baseline EMS or request), clamped to the engine's closed-throttle..WOT torque,
//     the BSG's limits and the battery's current limits (the BSG torque is reduced until the
//     battery current is within limits);
//  6. delivered wheel force from the powertrain; the friction brakes absorb any excess over the
//     wanted force; delivered acceleration and the speed at the end of the step (never below 0);
//  7. fuel = engineFuelRate_gps(w, T) dt (zero in fuel cut and with the engine off), battery current
//     from the terminal power, SoC by coulomb counting.
#include "model/vehicle_params.hpp"
#include "plant/plant_params.hpp"
#include "plant/plant_types.hpp"

namespace eco::plant {

class Plant {
 public:
  // Copies p and ems; initial is the state before the first step.
  Plant(const model::VehicleParams& p, const EmsParams& ems, const PlantState& initial);

  PlantStepOutput step(const PlantStepInput& in);
  const PlantState& state() const { return state_; }

 private:
  // Crank operating point for the wanted turbine torque with the engine running.
  struct CrankPoint {
    float engine_speed_radps;
    float crank_wanted_nm;  // engine + belt x BSG torque the crank must give
    bool locked;            // lock-up clutch closed
    bool neutral;           // gearbox in neutral (standing, braking)
    bool coupled;           // converter open but running without slip (overrun, light load)
  };
  CrankPoint crankPoint(float v_mps, float w_turb_radps, float turbine_wanted_nm, bool standing_braking) const;
  // Turbine torque delivered for crank torque crank_nm at the operating point.
  float turbineTorque_nm(const CrankPoint& cp, float w_turb_radps, float crank_nm) const;
  // Largest crank torque the engine and BSG can give at w (BSG within its limits and SoC window).
  float crankCapacity_nm(float w_radps) const;
  // Reduces |bsg_torque_nm| until the battery current for it (plus extra_w) is within the limits.
  float limitBsgByBattery(float w_bsg_radps, float bsg_torque_nm, float extra_w, float* current_a,
                          float* bsg_el_w) const;

  model::VehicleParams p_;
  EmsParams ems_;
  PlantState state_;
};

}  // namespace eco::plant
