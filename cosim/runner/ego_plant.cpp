#include "cosim/runner/ego_plant.hpp"

#include <algorithm>
#include <cmath>

#include "model/vehicle_model.hpp"
#include "plant/baseline_ems.hpp"

namespace eco::cosim {
namespace {

constexpr float kForceTolerance_n = 5.0f;        // what counts as "delivered" in the engine correction
constexpr int kBisections = 14;                  // 2000 N m / 2^14 ~ 0.1 N m
constexpr float kEngineTorqueLow_nm = -1000.0f;  // below any closed-throttle torque: the plant clamps
constexpr float kEngineTorqueHigh_nm = 1000.0f;  // above any full-load torque: the plant clamps
constexpr float kBsgTorqueLow_nm = -1000.0f;     // below any generating limit: the plant clamps

// The least x in [lo, hi] with ok(x) within 2^-kBisections of the bracket, ok false below it and true above
// (hi when ok holds on the whole bracket).
template <class Ok>
float leastWith(float lo, float hi, Ok ok) {
  for (int i = 0; i < kBisections; ++i) {
    const float mid = 0.5f * (lo + hi);
    (ok(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

EgoPlant::EgoPlant(const params::VehicleConfig& cfg, float soc_start, float engine_temp_c)
    : cfg_(cfg), plant_(cfg.vehicle, cfg.ems, cfg.thermal, plant::PlantState{soc_start, 0, true, engine_temp_c}) {}

plant::PlantStepOutput EgoPlant::step(float v0_mps, float accel_mps2, float grade_rad, float dt_s,
                                      const std::optional<SplitCommand>& split) {
  plant::PlantStepInput in{std::max(v0_mps, 0.0f), accel_mps2, grade_rad, dt_s, std::nullopt};
  if (!split) {
    const plant::PlantStepOutput o = plant_.step(in);
    book(in, o);
    return o;
  }
  const auto& p = cfg_.vehicle;
  const float f_want = model::effectiveMass_kg(p) * accel_mps2 + model::roadLoadForce_n(p, in.speed_mps, grade_rad);
  const bool standing_braking = in.speed_mps < 0.05f && accel_mps2 <= 0.0f;
  const bool engine_on =
      plant::baselineEngineOn(cfg_.ems, in.speed_mps, standing_braking ? 0.0f : f_want, plant_.state().soc);
  auto trial = [&](float t_eng, float t_bsg) {
    plant::Plant copy = plant_;
    plant::PlantStepInput t = in;
    t.split = plant::TorqueSplitRequest{engine_on, t_eng, t_bsg};
    return copy.step(t);
  };
  float t_eng = split->engine_torque_nm;
  float t_bsg = split->bsg_torque_nm;
  if (engine_on) {
    const plant::PlantStepOutput first = trial(t_eng, t_bsg);
    if (!first.demand_met && first.fuel_cut && t_bsg < 0.0f) {
      // Braking harder than SUMO's deceleration on a planned fuel cut: the BSG generates less (the least
      // reduction that delivers it), the engine stays cut. Firing it instead would burn fuel to charge
      // the battery in a deceleration the DP planned without fuel (a station crossed within a plant step
      // asks for a deceleration the DP's 10 m step did not).
      const auto met = [&](float tb) { return trial(t_eng, tb).demand_met; };
      t_bsg = met(0.0f) ? leastWith(t_bsg, 0.0f, met) : 0.0f;
    }
    if (!trial(t_eng, t_bsg).demand_met) {
      // Short of SUMO's acceleration: the least engine torque that delivers it (or full load).
      const auto met = [&](float te) { return trial(te, t_bsg).demand_met; };
      if (met(kEngineTorqueHigh_nm)) t_eng = leastWith(t_eng, kEngineTorqueHigh_nm, met);
      else t_eng = kEngineTorqueHigh_nm;
    } else if (in.speed_mps > 0.05f && first.brake_force_n < -kForceTolerance_n) {
      // The brakes would burn powertrain work: the engine torque at which the powertrain just delivers
      // the wanted force (hi keeps a hair of braking, so the demand stays met; closed throttle if even
      // that is too much, and then the brakes do work, as they would for any driver).
      t_eng = leastWith(kEngineTorqueLow_nm, t_eng, [&](float te) {
        const plant::PlantStepOutput o = trial(te, t_bsg);
        return o.demand_met && o.brake_force_n < -kForceTolerance_n;
      });
    }
    max_correction_nm_ = std::max(max_correction_nm_, std::fabs(t_eng - split->engine_torque_nm));
  }
  if (engine_on && in.speed_mps > 0.05f && trial(t_eng, t_bsg).brake_force_n < -kForceTolerance_n) {
    // Still braking with the engine at closed throttle: the BSG takes the brakes' work as far as it can
    // (the least BSG torque at which the demand is still met; the plant clamps it to the generating and SoC
    // limits), as the baseline's energy management does in overrun. Without this the DP's torque, chosen
    // for its own 10 m step, would leave to the friction brakes energy that the powertrain could recover.
    t_bsg = leastWith(kBsgTorqueLow_nm, t_bsg, [&](float tb) { return trial(t_eng, tb).demand_met; });
  }
  in.split = plant::TorqueSplitRequest{engine_on, t_eng, t_bsg};
  const plant::PlantStepOutput o = plant_.step(in);
  book(in, o);
  return o;
}

void EgoPlant::book(const plant::PlantStepInput& in, const plant::PlantStepOutput& o) {
  balance_.add(cfg_.vehicle, o, in.speed_mps, in.dt_s);
  if (gap_) gap_->add(in, o);
}

}  // namespace eco::cosim
