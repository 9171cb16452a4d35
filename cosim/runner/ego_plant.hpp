#pragma once
// EgoPlant: scores the ego's drive with the powertrain plant (controller/plant), the same way for every
// controller.
//
// SUMO owns the position: each step the plant gets the speed the ego had at the start of the step and the
// acceleration SUMO then gave it, and must deliver exactly that (DESIGN.md: "the plant computes fuel and
// SoC from the speed the ego really drove and the torque split its controller asked for").
//  - No split (baseline, glosa, and dp-mpc's fallback steps): the plant's rule-based energy management.
//  - A split from the DP policy (T_eng, T_bsg): the BSG torque is the policy's; the engine torque starts
//    at the policy's and is corrected, by bisection on the plant itself, until the powertrain delivers the
//    wanted wheel force (up if it falls short, down if the brakes would burn the excess while the engine
//    is above closed throttle). This is what the baseline's engine does too ("the engine makes up the
//    rest"), so the two differ only in the speed they drove and in the electric part of the split: the
//    DP's torques were computed for its own 10 m steps, and applied unchanged they would let SUMO move
//    the car with work the plant never paid for, or brake away work it did pay for. Where the brakes
//    still work with the engine at closed throttle, the BSG regenerates that work instead, up to its
//    generating and SoC limits (brake blending, as the baseline's energy management does in overrun).
//  - Start-stop: the baseline's rule (plant::baselineEngineOn) for every controller.
#include <optional>

#include "params/vehicle_config.hpp"
#include "plant/energy_balance.hpp"
#include "plant/model_gap.hpp"
#include "plant/plant.hpp"

namespace eco::cosim {

struct SplitCommand {
  float engine_torque_nm = 0.0f;
  float bsg_torque_nm = 0.0f;
};

class EgoPlant {
 public:
  // engine_temp_c: the engine's temperature at the start; NaN: warm (the thermostat's).
  EgoPlant(const params::VehicleConfig& cfg, float soc_start, float engine_temp_c = plant::PlantState::kWarmEngine);
  // One step of dt_s from speed v0_mps with SUMO's acceleration accel_mps2 on grade_rad.
  plant::PlantStepOutput step(float v0_mps, float accel_mps2, float grade_rad, float dt_s,
                              const std::optional<SplitCommand>& split);
  float soc() const { return plant_.state().soc; }
  // Largest engine-torque correction applied to a DP split so far (N m), for the summary.
  float maxEngineCorrection_nm() const { return max_correction_nm_; }
  // Where the fuel's energy went over the steps so far.
  const plant::EnergyBalance& balance() const { return balance_; }
  // From now on, every step also evaluates the DP's model along the driven trace, in spatial steps of dd_m.
  void meterModelGap(float dd_m) { gap_.emplace(cfg_.vehicle, dd_m); }
  // The plant's fuel against the DP's model over the metered steps (nullopt: not metered).
  std::optional<plant::ModelGap> modelGap() const { return gap_ ? std::optional(gap_->gap()) : std::nullopt; }

 private:
  params::VehicleConfig cfg_;
  plant::Plant plant_;
  float max_correction_nm_ = 0.0f;
  plant::EnergyBalance balance_;
  std::optional<plant::ModelGapMeter> gap_;
  // Books a step that ran into the balance and the model-gap meter.
  void book(const plant::PlantStepInput& in, const plant::PlantStepOutput& o);
};

}  // namespace eco::cosim
