#include "plant/shift_logic.hpp"

#include <algorithm>

#include "model/driveline.hpp"

namespace eco::plant {

int nextGear(const model::VehicleParams& p, int gear, float v_mps, float pedal) {
  gear = std::clamp(gear, 0, p.n_gears - 1);
  while (gear < p.n_gears - 1 && v_mps > model::upshiftSpeed_mps(p, gear, pedal)) ++gear;
  while (gear > 0 && v_mps < model::upshiftSpeed_mps(p, gear - 1, pedal) - p.shift_hysteresis_mps) --gear;
  while (gear < p.n_gears - 1 && model::turbineSpeed_radps(p, v_mps, gear) > p.eng_max_speed_radps) ++gear;
  return gear;
}

}  // namespace eco::plant
