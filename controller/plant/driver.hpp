#pragma once
// Speed-tracking driver for forward-looking cycle runs: a PI controller on the speed error with the
// target's acceleration as feed-forward, a_cmd = a_ff + kp e + ki integral(e). The integral is
// clamped (anti-windup), frozen while the powertrain cannot deliver, and reset at rest.
#include "plant/plant_params.hpp"

namespace eco::plant {

class SpeedDriver {
 public:
  explicit SpeedDriver(const DriverParams& d) : d_(d) {}

  // Acceleration wanted over the next dt_s to follow a target that goes from v_target_mps now to
  // v_target_next_mps at the end of the step, with the car at v_mps.
  float command(float v_target_mps, float v_target_next_mps, float v_mps, float dt_s);

  // Tells the driver whether the last command was delivered (no integration while saturated).
  void reportSaturated(bool saturated) { saturated_ = saturated; }

 private:
  DriverParams d_;
  float integral_m_ = 0.0f;
  bool saturated_ = false;
};

}  // namespace eco::plant
