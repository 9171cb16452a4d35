#include "plant/plant.hpp"

#include <algorithm>
#include <cmath>

#include "model/vehicle_model.hpp"
#include "plant/baseline_ems.hpp"
#include "plant/engine_thermal.hpp"
#include "plant/shift_logic.hpp"

namespace eco::plant {
namespace {

constexpr float kStandstill_mps = 0.05f;   // below this the car counts as standing
constexpr float kForceTolerance_n = 1.0f;  // demand counts as met within this

}  // namespace

Plant::Plant(const model::VehicleParams& p, const EmsParams& ems, const ThermalParams& th, const PlantState& initial)
    : p_(p), ems_(ems), th_(th), state_(initial) {
  if (std::isnan(state_.engine_temp_c)) state_.engine_temp_c = th_.thermostat_c;
}

void Plant::soak(double duration_s) {
  state_.engine_temp_c = temperatureAfterSoak(th_, state_.engine_temp_c, state_.ambient_c, duration_s);
  state_.engine_on = false;
}

void Plant::warmUp(PlantStepOutput* out, float dt_s) {
  const float brake_w = out->engine_torque_nm * out->engine_speed_radps;
  const float waste_w = out->engine_on ? out->fuel_rate_gps * p_.fuel_lhv_j_per_g - brake_w : 0.0f;
  const ThermalStep ts =
      thermalStep(th_, state_.engine_temp_c, state_.ambient_c, waste_w, out->engine_speed_radps, dt_s);
  out->heat_to_engine_w = ts.heat_to_engine_w;
  out->radiator_w = ts.radiator_w;
  out->engine_temp_c = ts.temp_end_c;
  state_.engine_temp_c = ts.temp_end_c;
}

float Plant::fuelRate_gps(float w_radps, float t_eng_nm, float* cold_friction_nm) const {
  *cold_friction_nm = 0.0f;
  const float warm_gps = model::engineFuelRate_gps(p_, w_radps, t_eng_nm);
  if (warm_gps <= 0.0f) return warm_gps;  // fuel cut: nothing burnt, cold or warm
  const float extra_nm = coldFrictionTorque_nm(th_, model::engineClosedThrottleTorque_nm(p_, w_radps),
                                               state_.engine_temp_c);
  if (extra_nm <= 0.0f) return warm_gps;
  *cold_friction_nm = extra_nm;
  // The warm map at the torque the engine must give to cover its brake torque and the extra friction.
  return model::engineFuelRate_gps(p_, w_radps, std::max(t_eng_nm, 0.0f) + extra_nm);
}

float Plant::crankCapacity_nm(float w_radps) const {
  const float w_bsg = model::bsgSpeed_radps(p_, w_radps);
  const float bsg_nm =
      state_.soc > p_.soc_min && w_bsg <= p_.bsg_max_speed_radps ? model::bsgMaxTorque_nm(p_, w_bsg) : 0.0f;
  return model::engineMaxTorque_nm(p_, w_radps) + p_.bsg_belt_ratio * bsg_nm;
}

Plant::CrankPoint Plant::crankPoint(float v_mps, float w_turb_radps, float turbine_wanted_nm,
                                    bool standing_braking) const {
  const float w_idle = p_.eng_idle_speed_radps;
  if (standing_braking) return {w_idle, 0.0f, false, true, false};
  if (v_mps >= p_.tc_lockup_speed_mps && w_turb_radps >= w_idle) {
    return {std::min(w_turb_radps, p_.eng_max_speed_radps), turbine_wanted_nm, true, false, false};
  }
  const float w_lo = std::max(w_idle, w_turb_radps);
  const float w_hi = p_.eng_max_speed_radps;
  if (turbine_wanted_nm <= model::tcTurbineTorque_nm(p_, w_lo, w_turb_radps)) {
    // Turbine at or above idle: overrun or light load, the converter runs coupled (slip neglected).
    if (w_turb_radps >= w_idle) return {w_turb_radps, turbine_wanted_nm, false, false, true};
    // Below idle: the idle governor holds the engine at idle and the converter creeps.
    return {w_idle, model::tcImpellerTorque_nm(p_, w_idle, w_turb_radps), false, false, false};
  }
  float w = model::tcImpellerSpeedForTurbineTorque_radps(p_, w_turb_radps, turbine_wanted_nm, w_lo, w_hi);
  if (model::tcImpellerTorque_nm(p_, w, w_turb_radps) > crankCapacity_nm(w)) {
    // Stall-limited: the engine (and BSG) can only pull the impeller to where it absorbs their maximum.
    float lo = w_lo, hi = w;
    for (int it = 0; it < 40; ++it) {
      const float mid = 0.5f * (lo + hi);
      if (model::tcImpellerTorque_nm(p_, mid, w_turb_radps) < crankCapacity_nm(mid)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    w = lo;
  }
  return {w, model::tcImpellerTorque_nm(p_, w, w_turb_radps), false, false, false};
}

float Plant::turbineTorque_nm(const CrankPoint& cp, float w_turb_radps, float crank_nm) const {
  if (cp.neutral) return 0.0f;
  if (cp.locked || cp.coupled || crank_nm <= 0.0f) return crank_nm;
  return model::tcTorqueRatio(p_, model::tcSpeedRatio(cp.engine_speed_radps, w_turb_radps)) * crank_nm;
}

float Plant::limitBsgByBattery(float w_bsg_radps, float bsg_torque_nm, float extra_w, float* current_a,
                               float* bsg_el_w) const {
  auto feasible = [&](float t_nm, float* i_a, float* el_w) {
    *el_w = model::bsgElectricalPower_w(p_, w_bsg_radps, t_nm);
    return model::batteryCurrent_a(p_, static_cast<float>(state_.soc), *el_w + p_.aux_power_w + extra_w, i_a);
  };
  if (feasible(bsg_torque_nm, current_a, bsg_el_w)) return bsg_torque_nm;
  // Largest fraction of the torque the battery allows, by bisection on [0, 1].
  float lo = 0.0f, hi = 1.0f;
  float i_a = 0.0f, el_w = 0.0f;
  if (!feasible(0.0f, &i_a, &el_w)) {
    // Even the auxiliaries alone exceed the limit (an empty pack): report the current they draw.
    *bsg_el_w = 0.0f;
    *current_a = (p_.aux_power_w + extra_w) / model::lookup(p_.bat_ocv_v, static_cast<float>(state_.soc));
    return 0.0f;
  }
  for (int it = 0; it < 30; ++it) {
    const float mid = 0.5f * (lo + hi);
    if (feasible(mid * bsg_torque_nm, &i_a, &el_w)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  feasible(lo * bsg_torque_nm, current_a, bsg_el_w);
  return lo * bsg_torque_nm;
}

// Steps 1-3 of plant.hpp: the wanted force, the gear, engine on or off and a restart's cranking power.
struct Plant::Demand {
  float v_mps, dt_s, mass_kg, f_road_n, f_want_n;
  bool standing, standing_braking;
  int gear;
  float w_turb_radps, turbine_want_nm;
  bool engine_on, restarted;
  float crank_w;  // cranking energy 1/2 J w_idle^2 over the step of a restart, drawn through the BSG
};

// Steps 4-5: the crank's operating point and torques, and the battery current they draw.
struct Plant::Drive {
  float w_eng_radps = 0.0f, t_eng_nm = 0.0f, t_bsg_nm = 0.0f, w_bsg_radps = 0.0f, bsg_el_w = 0.0f, current_a = 0.0f;
  float turbine_nm = 0.0f, turbine_free_nm = 0.0f;
  // Crank-side inertia torque per unit vehicle acceleration, with the converter locked (open, the
  // converter decouples the engine and its speed follows the converter's quasi-static balance).
  float inertia_nm_per_mps2 = 0.0f;
  float crank_del_nm = 0.0f;  // engine + belt x BSG torque delivered at the crank
  bool gearbox_idle = false;  // nothing turns the gearbox: no spin loss, no force
};

Plant::Demand Plant::demand(const PlantStepInput& in, PlantStepOutput* out) const {
  Demand d{};
  d.v_mps = std::max(in.speed_mps, 0.0f);
  d.dt_s = in.dt_s;
  d.mass_kg = model::effectiveMass_kg(p_);
  d.f_road_n = model::roadLoadForce_n(p_, d.v_mps, in.grade_rad);
  d.f_want_n = d.mass_kg * in.accel_mps2 + d.f_road_n;
  d.standing = d.v_mps < kStandstill_mps;
  d.standing_braking = d.standing && in.accel_mps2 <= 0.0f;
  const float f_full = model::fullLoadWheelForce_n(p_, d.v_mps);
  out->pedal = f_full > 0.0f ? d.f_want_n / f_full : 0.0f;

  d.gear = d.standing ? 0 : nextGear(p_, state_.gear, d.v_mps, std::clamp(out->pedal, 0.0f, 1.0f));
  d.w_turb_radps = model::turbineSpeed_radps(p_, d.v_mps, d.gear);
  d.turbine_want_nm = model::inputTorqueForWheel_nm(p_, d.f_want_n * p_.wheel_radius_m, d.gear);
  const float traction_want_n = d.standing_braking ? 0.0f : d.f_want_n;
  const bool wants_on =
      in.split ? in.split->engine_on : baselineEngineOn(ems_, d.v_mps, traction_want_n, static_cast<float>(state_.soc));
  out->stop_inhibited_cold = !wants_on && state_.engine_temp_c < th_.start_stop_min_c;
  d.engine_on = wants_on || out->stop_inhibited_cold;
  d.restarted = d.engine_on && !state_.engine_on;
  if (d.restarted) {
    const float w_idle = p_.eng_idle_speed_radps;
    const float eta = model::lookup(p_.bsg_efficiency, model::bsgSpeed_radps(p_, w_idle), 0.0f);
    d.crank_w = 0.5f * p_.eng_inertia_kgm2 * w_idle * w_idle / std::max(eta, 0.05f) / d.dt_s;
  }
  return d;
}

Plant::Drive Plant::drive(const Demand& d, const PlantStepInput& in, PlantStepOutput* out) const {
  Drive dr;
  dr.gearbox_idle = d.standing;
  if (!d.engine_on) {
    limitBsgByBattery(0.0f, 0.0f, d.crank_w, &dr.current_a, &dr.bsg_el_w);
    out->tc_speed_ratio = 0.0f;
    return dr;
  }
  const CrankPoint cp = crankPoint(d.v_mps, d.w_turb_radps, d.turbine_want_nm, d.standing_braking);
  dr.gearbox_idle = cp.neutral;
  if (cp.locked) dr.inertia_nm_per_mps2 = p_.eng_inertia_kgm2 * model::overallRatio(p_, d.gear) / p_.wheel_radius_m;
  const float crank_want = cp.crank_wanted_nm + dr.inertia_nm_per_mps2 * in.accel_mps2;
  dr.w_eng_radps = cp.engine_speed_radps;
  dr.w_bsg_radps = model::bsgSpeed_radps(p_, dr.w_eng_radps);
  const float t_ct = model::engineClosedThrottleTorque_nm(p_, dr.w_eng_radps);
  const float t_max = model::engineMaxTorque_nm(p_, dr.w_eng_radps);
  const float belt = p_.bsg_belt_ratio;
  if (in.split) {
    dr.t_eng_nm = std::clamp(in.split->engine_torque_nm, t_ct, t_max);
    // The SoC window holds for any controller: no discharge at or below soc_min, no charge at or above soc_max.
    const float tb_max = state_.soc <= p_.soc_min ? 0.0f : model::bsgMaxTorque_nm(p_, dr.w_bsg_radps);
    const float tb_min = state_.soc >= p_.soc_max ? 0.0f : model::bsgMinTorque_nm(p_, dr.w_bsg_radps);
    dr.t_bsg_nm = std::clamp(in.split->bsg_torque_nm, tb_min, tb_max);
  } else {
    const EmsSplit s = baselineSplit(p_, ems_, dr.w_eng_radps, crank_want, static_cast<float>(state_.soc));
    dr.t_eng_nm = s.engine_torque_nm;
    dr.t_bsg_nm = s.bsg_torque_nm;
  }
  dr.t_bsg_nm = limitBsgByBattery(dr.w_bsg_radps, dr.t_bsg_nm, d.crank_w, &dr.current_a, &dr.bsg_el_w);
  // The baseline's engine makes up what the battery would not let the BSG give.
  if (!in.split) dr.t_eng_nm = std::clamp(crank_want - belt * dr.t_bsg_nm, t_ct, t_max);
  dr.crank_del_nm = dr.t_eng_nm + belt * dr.t_bsg_nm;
  dr.turbine_free_nm = turbineTorque_nm(cp, d.w_turb_radps, dr.crank_del_nm);
  dr.turbine_nm = dr.turbine_free_nm - dr.inertia_nm_per_mps2 * in.accel_mps2;
  out->tc_locked = cp.locked;
  out->tc_speed_ratio = cp.locked || cp.coupled ? 1.0f : model::tcSpeedRatio(dr.w_eng_radps, d.w_turb_radps);
  return dr;
}

void Plant::wheelMotion(const Demand& d, Drive* dr, PlantStepOutput* out) const {
  const float r = p_.wheel_radius_m;
  const float mass = d.mass_kg, f_road = d.f_road_n, f_want = d.f_want_n, v = d.v_mps, dt = d.dt_s;
  // The friction brakes take whatever the powertrain gives beyond the wanted force.
  float f_pt = dr->gearbox_idle ? 0.0f : model::wheelTorque_nm(p_, dr->turbine_nm, d.gear) / r;
  float f_tr = std::min(f_want, f_pt);
  float accel = (f_tr - f_road) / mass;
  const float inertia = dr->inertia_nm_per_mps2;
  if (f_pt < f_want && inertia > 0.0f) {
    // Short of the wanted force, the car accelerates less and the crank inertia takes less torque:
    // solve f_pt(a) = M a + F_road with turbine torque = crank_del - inertia a (linear in a).
    const float net_nm = dr->crank_del_nm - p_.gearbox_spin_loss_nm;
    const float ratio = model::overallRatio(p_, d.gear);
    const float k =
        (net_nm - inertia * accel >= 0.0f ? ratio * p_.gearbox_efficiency : ratio / p_.gearbox_efficiency) / r;
    accel = (net_nm * k - f_road) / (mass + inertia * k);
    dr->turbine_nm = dr->crank_del_nm - inertia * accel;
    f_pt = model::wheelTorque_nm(p_, dr->turbine_nm, d.gear) / r;
    f_tr = f_pt;
    accel = (f_tr - f_road) / mass;
  }
  float v_end = v + accel * dt;
  if (v_end < 0.0f) {
    // The brakes stop the car at the end of the step and then hold it (also against a grade).
    f_tr = f_road - mass * v / dt;
    accel = -v / dt;
    v_end = 0.0f;
  }
  out->speed_end_mps = v_end;
  out->accel_mps2 = accel;
  out->wheel_force_n = f_tr;
  out->powertrain_force_n = f_pt;
  out->brake_force_n = f_tr - f_pt;
  out->road_force_n = f_road;
  out->demand_met = f_tr >= f_want - kForceTolerance_n;
}

void Plant::bookPowertrain(const Demand& d, const Drive& dr, PlantStepOutput* out) const {
  out->gear = d.gear;
  out->turbine_speed_radps = d.w_turb_radps;
  out->engine_on = d.engine_on;
  out->engine_restarted = d.restarted;
  out->engine_speed_radps = dr.w_eng_radps;
  out->engine_torque_nm = dr.t_eng_nm;
  out->fuel_rate_gps = d.engine_on ? fuelRate_gps(dr.w_eng_radps, dr.t_eng_nm, &out->cold_friction_nm) : 0.0f;
  out->fuel_cut = d.engine_on && out->fuel_rate_gps == 0.0f;
  out->fuel_g = out->fuel_rate_gps * d.dt_s + (d.restarted ? p_.eng_restart_fuel_g : 0.0f);
  out->bsg_speed_radps = dr.w_bsg_radps;
  out->bsg_torque_nm = dr.t_bsg_nm;
  out->bsg_electrical_w = dr.bsg_el_w;
  out->battery_power_w = dr.bsg_el_w + p_.aux_power_w + d.crank_w;
  out->battery_current_a = dr.current_a;
  out->battery_chemical_w = model::lookup(p_.bat_ocv_v, static_cast<float>(state_.soc)) * dr.current_a;
  out->cranking_w = d.crank_w;
  out->crank_power_w = dr.crank_del_nm * dr.w_eng_radps;
  out->turbine_power_w = dr.turbine_free_nm * d.w_turb_radps;
  out->gearbox_input_power_w = dr.turbine_nm * d.w_turb_radps;
}

PlantStepOutput Plant::step(const PlantStepInput& in) {
  PlantStepOutput out{};
  const Demand d = demand(in, &out);
  Drive dr = drive(d, in, &out);
  wheelMotion(d, &dr, &out);
  bookPowertrain(d, dr, &out);
  warmUp(&out, d.dt_s);
  // model::socAfter's coulomb counting, carried in double precision.
  state_.soc -= static_cast<double>(dr.current_a) * d.dt_s / p_.bat_capacity_as;
  out.soc = static_cast<float>(state_.soc);
  state_.gear = d.gear;
  state_.engine_on = d.engine_on;
  return out;
}

}  // namespace eco::plant
