#include "plant/shift_logic.hpp"

#include <algorithm>

#include "model/driveline.hpp"
#include "model/engine.hpp"

namespace eco::plant {

float fullLoadWheelForce_n(const model::VehicleParams& p, float v_mps) {
  float best_n = 0.0f;
  for (int g = 0; g < p.n_gears; ++g) {
    const float w = model::crankSpeed_radps(p, v_mps, g);
    if (w > p.eng_max_speed_radps) continue;
    const float t_wheel = model::wheelTorque_nm(p, model::engineMaxTorque_nm(p, w), g);
    best_n = std::max(best_n, t_wheel / p.wheel_radius_m);
  }
  return best_n;
}

int nextGear(const model::VehicleParams& p, int gear, float v_mps, float pedal) {
  gear = std::clamp(gear, 0, p.n_gears - 1);
  while (gear < p.n_gears - 1 && v_mps > model::upshiftSpeed_mps(p, gear, pedal)) ++gear;
  while (gear > 0 && v_mps < model::upshiftSpeed_mps(p, gear - 1, pedal) - p.shift_hysteresis_mps) --gear;
  while (gear < p.n_gears - 1 && model::turbineSpeed_radps(p, v_mps, gear) > p.eng_max_speed_radps) ++gear;
  return gear;
}

}  // namespace eco::plant
