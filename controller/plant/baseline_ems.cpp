#include "plant/baseline_ems.hpp"

#include <algorithm>

#include "model/bsg.hpp"
#include "model/engine.hpp"

namespace eco::plant {

bool baselineEngineOn(const EmsParams& ems, float v_mps, float wheel_force_wanted_n, float soc) {
  const bool may_stop = v_mps < ems.start_stop_speed_mps && wheel_force_wanted_n <= 0.0f;
  return !(may_stop && soc > ems.start_stop_soc_min);
}

EmsSplit baselineSplit(const model::VehicleParams& p, const EmsParams& ems, float w_radps, float crank_wanted_nm,
                       float soc) {
  const float w_bsg = model::bsgSpeed_radps(p, w_radps);
  float tb_max = w_bsg <= p.bsg_max_speed_radps ? model::bsgMaxTorque_nm(p, w_bsg) : 0.0f;
  float tb_min = w_bsg <= p.bsg_max_speed_radps ? model::bsgMinTorque_nm(p, w_bsg) : 0.0f;
  if (soc <= p.soc_min) tb_max = 0.0f;  // no discharge below the window
  if (soc >= p.soc_max) tb_min = 0.0f;  // no charge above it
  const float t_ct = model::engineClosedThrottleTorque_nm(p, w_radps);
  const float t_max = model::engineMaxTorque_nm(p, w_radps);
  const float belt = p.bsg_belt_ratio;

  if (crank_wanted_nm < t_ct) {
    const float t_bsg = std::clamp((crank_wanted_nm - t_ct) / belt, tb_min, 0.0f);
    return {t_ct, t_bsg};
  }
  // Charge-sustaining power, positive = assist; mechanical torque at the BSG shaft.
  const float p_cs =
      std::clamp(ems.cs_gain_w_per_soc * (soc - ems.soc_target), -ems.cs_max_power_w, ems.cs_max_power_w);
  float t_bsg = w_bsg > 1.0f ? p_cs / w_bsg : 0.0f;
  // Assist only while there is traction to assist: never motor the engine below zero torque.
  if (crank_wanted_nm <= 0.0f) t_bsg = std::min(t_bsg, 0.0f);
  if (soc > ems.assist_soc_min && crank_wanted_nm > ems.assist_load_fraction * t_max) {
    t_bsg = std::max(t_bsg, (crank_wanted_nm - ems.assist_load_fraction * t_max) / belt);
  }
  // Boost above WOT; near WOT, generate only what the engine has left.
  t_bsg = std::max(t_bsg, (crank_wanted_nm - t_max) / belt);
  if (crank_wanted_nm > 0.0f) t_bsg = std::min(t_bsg, crank_wanted_nm / belt);
  t_bsg = std::clamp(t_bsg, tb_min, tb_max);
  const float t_eng = std::clamp(crank_wanted_nm - belt * t_bsg, t_ct, t_max);
  return {t_eng, t_bsg};
}

}  // namespace eco::plant
