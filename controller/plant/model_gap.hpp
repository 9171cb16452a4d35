#pragma once
// The DP's model against the plant on the drive the plant scored. Fed each plant step as it is driven, it
// evaluates the DP's quasi-static model (controller/model, the functions every DP backend evaluates) along the
// same speed trace, twice:
//   time domain     at the plant's step, with the plant's BSG torque, the model's gear (shift map without
//                   hysteresis), crank speed (locked converter, idle floor), crank inertia and fuel cut; a
//                   standing car burns nothing (the DP's wait: engine off) and each stop costs one restart;
//   DP's steps      model::spatialStep over segments of at least dd_m (one ends where the car comes to rest)
//                   from the segment's start speed, with the engine torque that gives the segment's end speed and
//                   the segment's mean BSG torque: the DP's own integration.
// The plant's fuel less the time-domain model's is split by what the plant did in each step, so that the
// terms add up to the difference exactly:
//   standing idle      fuel of the engine running while the car stands (the model: none);
//   restarts           the plant's restart fuel less the model's one restart per stop;
//   rolling engine off start-stop while the car still rolls: minus the model's fuel over those steps;
//   converter          the converter open (below lock-up): the plant's fuel less the model's at the plant's gear;
//   gear               the model at the plant's gear less the model at its own, over the steps the engine runs;
//   closed throttle    the plant's engine fired within 1 N m of closed throttle, where the model
//                      cuts fuel (the baseline EMS's overrun split recomputed in float lands just above it);
//   locked residual    the converter locked: the plant's fuel less the model's at the plant's gear (a cold
//                      engine's friction, the plant's full-load and battery limits);
// and integration is the DP's steps less the time-domain model. Battery energy is the same on both sides
// (the plant's BSG torque), except for the plant's cranking energy, booked in its energy balance.
#include <string>
#include <vector>

#include "model/vehicle_params.hpp"
#include "plant/plant_types.hpp"

namespace eco::plant {

struct ModelGap {
  double plant_g = 0.0;        // the plant's fuel, restarts included
  double model_time_g = 0.0;   // the model at the plant's step along the same trace
  double model_steps_g = 0.0;  // the model in the DP's spatial steps along the same trace
  // plant_g - model_time_g, by cause (they sum to it).
  double standing_idle_g = 0.0;
  double restarts_g = 0.0;
  double rolling_engine_off_g = 0.0;
  double converter_g = 0.0;
  double gear_g = 0.0;
  double closed_throttle_g = 0.0;
  double locked_residual_g = 0.0;
  double integration_g = 0.0;  // model_steps_g - model_time_g
  // What the drive was.
  double standing_engine_on_s = 0.0;
  double standing_engine_off_s = 0.0;
  double converter_open_s = 0.0;   // moving, engine on, converter not locked
  double gear_differs_s = 0.0;     // moving, engine on, the model's gear not the plant's
  double model_full_load_s = 0.0;  // the model's engine torque beyond its full load (held there)
  int plant_restarts = 0;
  int model_stops = 0;
  int segments = 0;
  int segments_unreached = 0;  // spatial segments whose end speed no engine torque of the model reaches
};

// One named figure of the gap (JSON key with its unit, value), in the order of the struct.
struct ModelGapRow {
  std::string key;
  double value;
};
std::vector<ModelGapRow> modelGapRows(const ModelGap& g);

class ModelGapMeter {
 public:
  // dd_m: the DP's spatial step (the horizon's dd).
  ModelGapMeter(const model::VehicleParams& p, float dd_m);
  // One plant step: what it was asked (in, in.speed_mps the speed at its start) and what it did (out).
  void add(const PlantStepInput& in, const PlantStepOutput& out);
  // The gap so far, an unfinished spatial segment closed where the car is.
  ModelGap gap() const;

 private:
  struct Segment {
    bool open = false;
    float v0_mps = 0.0f;
    double length_m = 0.0, time_s = 0.0, bsg_nm_s = 0.0, grade_rad_s = 0.0;
    double model_time_g = 0.0;  // the time-domain model's fuel over it
  };
  void closeSegment(const Segment& s, float v1_mps, ModelGap* g) const;

  model::VehicleParams p_;
  float dd_m_;
  ModelGap gap_;
  Segment seg_;
  float v_last_mps_ = 0.0f;
  bool standing_ = false;
};

}  // namespace eco::plant
