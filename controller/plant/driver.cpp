#include "plant/driver.hpp"

#include <algorithm>

namespace eco::plant {

float SpeedDriver::command(float v_target_mps, float v_target_next_mps, float v_mps, float dt_s) {
  const float err = v_target_mps - v_mps;
  if (v_target_mps <= 0.0f && v_target_next_mps <= 0.0f && v_mps <= 0.0f) {
    integral_m_ = 0.0f;  // standing: nothing to track, forget the past
  } else if (!saturated_ || err < 0.0f) {
    integral_m_ = std::clamp(integral_m_ + err * dt_s, -d_.integral_limit_m, d_.integral_limit_m);
  }
  const float a_ff = (v_target_next_mps - v_target_mps) / dt_s;
  return a_ff + d_.kp_per_s * err + d_.ki_per_s2 * integral_m_;
}

}  // namespace eco::plant
