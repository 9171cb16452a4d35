#include "plant/model_gap.hpp"

#include <algorithm>
#include <cmath>

#include "model/vehicle_model.hpp"

namespace eco::plant {
namespace {

constexpr float kStandstill_mps = 0.05f;  // the plant's: below it the car stands
constexpr float kTorqueLow_nm = -3000.0f;  // below any braking a segment needs (at the crank)
constexpr float kTorqueHigh_nm = 1000.0f;  // above any full-load torque
constexpr int kBisections = 40;
constexpr float kReachTolerance_mps = 0.05f;  // a segment's end speed counts as reached within this
constexpr double kShortSegment_m = 0.5;      // shorter: booked at the time-domain model's fuel
// The plant's split puts the engine at closed throttle with the BSG taking the brakes' work up to a force
// tolerance (cosim/runner/ego_plant.cpp); recomputed from the delivered acceleration, that engine torque
// lands a fraction of a N m either side of closed throttle, where the model's fuel jumps from cut to fired.
constexpr float kFuelCutTolerance_nm = 1.0f;

struct ModelPoint {
  float fuel_rate_gps;
  int gear;
  bool full_load;  // the torque needed lies beyond the model's full load (held there)
};

// The model's engine at speed v_mps and acceleration accel_mps2 with BSG torque t_bsg_nm, in gear (-1: the
// model's shift map at the demanded load, as spatialStep chooses it): the crank torque from the model's force
// balance (crank inertia of that gear included), the engine's share of it, closed throttle with the brakes below.
ModelPoint modelPoint(const model::VehicleParams& p, float v_mps, float accel_mps2, float grade_rad, float t_bsg_nm,
                      int gear) {
  const auto crank_demand_nm = [&](int g) {
    const float f_n = (model::effectiveMass_kg(p) + model::crankInertiaMass_kg(p, g)) * accel_mps2 +
                      model::roadLoadForce_n(p, v_mps, grade_rad);
    return model::inputTorqueForWheel_nm(p, f_n * p.wheel_radius_m, g);
  };
  if (gear < 0) gear = model::gearForCrankTorque(p, v_mps, crank_demand_nm(model::gearForSpeed(p, v_mps, 0.0f)));
  const float w = std::min(model::crankSpeed_radps(p, v_mps, gear), p.eng_max_speed_radps);
  const float t_max = model::engineMaxTorque_nm(p, w);
  const float t_ct = model::engineClosedThrottleTorque_nm(p, w);
  float t_eng = crank_demand_nm(gear) - p.bsg_belt_ratio * t_bsg_nm;
  if (t_eng < t_ct + kFuelCutTolerance_nm) t_eng = t_ct;
  return {model::engineFuelRate_gps(p, w, std::min(t_eng, t_max)), gear, t_eng > t_max};
}

}  // namespace

ModelGapMeter::ModelGapMeter(const model::VehicleParams& p, float dd_m) : p_(p), dd_m_(dd_m) {}

void ModelGapMeter::add(const PlantStepInput& in, const PlantStepOutput& out) {
  const float v = in.speed_mps, a = out.accel_mps2, dt = in.dt_s;
  const float restart_g = out.engine_restarted ? p_.eng_restart_fuel_g : 0.0f;
  const float run_g = out.fuel_g - restart_g;
  gap_.plant_g += out.fuel_g;
  gap_.restarts_g += restart_g;
  if (out.engine_restarted) ++gap_.plant_restarts;
  v_last_mps_ = out.speed_end_mps;
  if (v < kStandstill_mps && a <= 0.0f) {
    gap_.standing_idle_g += run_g;
    (out.engine_on ? gap_.standing_engine_on_s : gap_.standing_engine_off_s) += dt;
    return;
  }
  const ModelPoint own = modelPoint(p_, v, a, in.grade_rad, out.bsg_torque_nm, -1);
  const ModelPoint at_plant = modelPoint(p_, v, a, in.grade_rad, out.bsg_torque_nm, out.gear);
  const double own_g = double(own.fuel_rate_gps) * dt, at_plant_g = double(at_plant.fuel_rate_gps) * dt;
  gap_.model_time_g += own_g;
  if (own.full_load) gap_.model_full_load_s += dt;
  if (!out.engine_on) {
    gap_.rolling_engine_off_g -= own_g;
  } else {
    gap_.gear_g += at_plant_g - own_g;
    if (own.gear != out.gear) gap_.gear_differs_s += dt;
    const float t_ct = model::engineClosedThrottleTorque_nm(p_, out.engine_speed_radps);
    if (run_g > 0.0f && out.engine_speed_radps >= p_.eng_min_fire_speed_radps &&
        out.engine_torque_nm < t_ct + kFuelCutTolerance_nm) {
      gap_.closed_throttle_g += run_g - at_plant_g;
    } else if (out.tc_locked) {
      gap_.locked_residual_g += run_g - at_plant_g;
    } else {
      gap_.converter_g += run_g - at_plant_g;
      gap_.converter_open_s += dt;
    }
  }
  if (!seg_.open) seg_ = Segment{true, v, 0.0, 0.0, 0.0, 0.0, 0.0};
  seg_.length_m += 0.5 * (v + out.speed_end_mps) * dt;
  seg_.time_s += dt;
  seg_.bsg_nm_s += double(out.bsg_torque_nm) * dt;
  seg_.grade_rad_s += double(in.grade_rad) * dt;
  seg_.model_time_g += own_g;
  const bool comes_to_rest = out.speed_end_mps < kStandstill_mps;
  if (comes_to_rest || seg_.length_m >= dd_m_) {
    closeSegment(seg_, comes_to_rest ? 0.0f : out.speed_end_mps, &gap_);
    seg_.open = false;
  }
  if (comes_to_rest && v >= kStandstill_mps) {
    // The DP's wait at a stop line costs one restart (waitCost); the engine is off while it stands.
    ++gap_.model_stops;
    gap_.restarts_g -= p_.eng_restart_fuel_g;
    gap_.model_time_g += p_.eng_restart_fuel_g;
    gap_.model_steps_g += p_.eng_restart_fuel_g;
  }
}

// One DP step over the segment: model::spatialStep from the segment's start speed with its mean BSG torque and
// grade, at the engine torque (by bisection) that gives the segment's end speed v1_mps (0: a stop at its end).
void ModelGapMeter::closeSegment(const Segment& s, float v1_mps, ModelGap* g) const {
  if (s.length_m < kShortSegment_m || (s.v0_mps < kStandstill_mps && v1_mps == 0.0f)) {
    g->model_steps_g += s.model_time_g;
    return;
  }
  const float dd = static_cast<float>(s.length_m);
  const float grade = static_cast<float>(s.grade_rad_s / s.time_s);
  // The BSG's mean torque, within its limits at the crank speeds of the light- and full-load gears.
  float t_bsg = static_cast<float>(s.bsg_nm_s / s.time_s);
  for (const float load : {0.0f, 1.0f}) {
    const float w_bsg =
        model::bsgSpeed_radps(p_, model::crankSpeed_radps(p_, s.v0_mps, model::gearForSpeed(p_, s.v0_mps, load)));
    t_bsg = std::clamp(t_bsg, model::bsgMinTorque_nm(p_, w_bsg), model::bsgMaxTorque_nm(p_, w_bsg));
  }
  const bool may_stop = v1_mps == 0.0f;
  const auto step = [&](float t_eng) { return model::spatialStep(p_, s.v0_mps, t_eng, t_bsg, grade, dd, may_stop); };
  // Faster than v1 (or beyond the engine's full load); false: at most v1 (or short of any feasible step).
  const auto faster = [&](float t_eng) {
    const model::StepResult r = step(t_eng);
    return r.feasible ? r.v_next_mps > v1_mps : t_eng > 0.0f;
  };
  float lo = kTorqueLow_nm, hi = kTorqueHigh_nm;
  for (int i = 0; i < kBisections; ++i) {
    const float mid = 0.5f * (lo + hi);
    (faster(mid) ? hi : lo) = mid;
  }
  model::StepResult r = step(lo);
  if (!r.feasible) r = step(hi);
  ++g->segments;
  if (!r.feasible || std::fabs(r.v_next_mps - v1_mps) > kReachTolerance_mps) ++g->segments_unreached;
  g->model_steps_g += r.feasible ? double(r.fuel_g) : s.model_time_g;
}

ModelGap ModelGapMeter::gap() const {
  ModelGap g = gap_;
  if (seg_.open) closeSegment(seg_, v_last_mps_ < kStandstill_mps ? 0.0f : v_last_mps_, &g);
  g.integration_g = g.model_steps_g - g.model_time_g;
  return g;
}

std::vector<ModelGapRow> modelGapRows(const ModelGap& g) {
  return {{"plant_g", g.plant_g},
          {"model_time_g", g.model_time_g},
          {"model_steps_g", g.model_steps_g},
          {"standing_idle_g", g.standing_idle_g},
          {"restarts_g", g.restarts_g},
          {"rolling_engine_off_g", g.rolling_engine_off_g},
          {"converter_g", g.converter_g},
          {"gear_g", g.gear_g},
          {"closed_throttle_g", g.closed_throttle_g},
          {"locked_residual_g", g.locked_residual_g},
          {"integration_g", g.integration_g},
          {"standing_engine_on_s", g.standing_engine_on_s},
          {"standing_engine_off_s", g.standing_engine_off_s},
          {"converter_open_s", g.converter_open_s},
          {"gear_differs_s", g.gear_differs_s},
          {"model_full_load_s", g.model_full_load_s},
          {"plant_restarts", double(g.plant_restarts)},
          {"model_stops", double(g.model_stops)},
          {"segments", double(g.segments)},
          {"segments_unreached", double(g.segments_unreached)}};
}

}  // namespace eco::plant
