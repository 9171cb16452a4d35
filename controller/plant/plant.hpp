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
//  7. fuel = engineFuelRate_gps(w, T + T_cold) dt (zero in fuel cut and with the engine off), T_cold the
//     extra friction of a cold engine (engine_thermal.hpp); battery current from the terminal power, SoC
//     by coulomb counting;
//  8. the engine's temperature from its waste heat, the surface loss and the thermostat. Below
//     ThermalParams::start_stop_min_c the engine is never stopped (a production cold rule: the engine
//     must warm up and keep the catalyst and the cabin heater supplied), whoever asks for the stop.
// The closed-throttle curve and the torque limits stay the warm engine's: a cold engine's extra drag
// in overrun would only shift work from the friction brakes to the engine.
#include "model/vehicle_params.hpp"
#include "plant/plant_params.hpp"
#include "plant/plant_types.hpp"

namespace eco::plant {

class Plant {
 public:
  // Copies p and ems; initial is the state before the first step.
  // A NaN initial.engine_temp_c starts the engine warm, at th.thermostat_c.
  Plant(const model::VehicleParams& p, const EmsParams& ems, const ThermalParams& th, const PlantState& initial);

  PlantStepOutput step(const PlantStepInput& in);
  // Key off for duration_s: the engine stops and cools towards the ambient; nothing else changes.
  void soak(double duration_s);
  const PlantState& state() const { return state_; }

 private:
  // One step in four parts (the numbers of the list above): what the driver asks (1-3), what the crank
  // gives (4-5), the wheel's forces and motion (6), the fuel and power flows booked into out (7).
  struct Demand;
  struct Drive;
  Demand demand(const PlantStepInput& in, PlantStepOutput* out) const;
  Drive drive(const Demand& d, const PlantStepInput& in, PlantStepOutput* out) const;
  // May lower dr->turbine_nm where the powertrain falls short of the wanted force (crank inertia).
  void wheelMotion(const Demand& d, Drive* dr, PlantStepOutput* out) const;
  void bookPowertrain(const Demand& d, const Drive& dr, PlantStepOutput* out) const;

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

  // The engine's temperature after the step that out describes (its waste heat, engine on or off).
  void warmUp(PlantStepOutput* out, float dt_s);
  // Fuel rate of the fired engine at (w, t_eng), a cold engine's extra friction included.
  float fuelRate_gps(float w_radps, float t_eng_nm, float* cold_friction_nm) const;

  model::VehicleParams p_;
  EmsParams ems_;
  ThermalParams th_;
  PlantState state_;
};

}  // namespace eco::plant
