// The DP's model against the plant on the EPA cycles the plant drives with its baseline energy management
// (plant/model_gap.hpp): the causes add up to the difference, the model agrees with the plant where they share
// the physics (converter locked, the same gear), and the model in the DP's steps stays within a stated share of
// the plant's fuel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "params/vehicle_config.hpp"
#include "plant/cycle_runner.hpp"
#include "plant/model_gap.hpp"

namespace {

using eco::plant::ModelGap;

constexpr float kDpStep_m = 10.0f;  // the DP's default spatial step (--dd)

ModelGap gapOver(const std::string& cycle) {
  const auto cfg = eco::params::loadConfig(eco::params::defaultVehicleIni());
  const auto c = eco::plant::loadDriveCycle(cycle, eco::params::defaultDataDir());
  const auto res = eco::plant::runDriveCycle(cfg, c, cfg.ems.soc_target);
  eco::plant::ModelGapMeter meter(cfg.vehicle, kDpStep_m);
  for (const auto& row : res.trace) {
    const eco::plant::PlantStepInput in{row.speed_mps, row.step.accel_mps2, 0.0f, cfg.plant.step_s, std::nullopt};
    meter.add(in, row.step);
  }
  const ModelGap g = meter.gap();
  EXPECT_NEAR(g.plant_g, res.summary.fuel_g, 1e-6 * res.summary.fuel_g) << cycle;
  std::printf("%s: plant %.1f g, model %.1f g (time domain), %.1f g (DP steps); idle %.2f, restarts %.2f, rolling "
              "engine off %.2f, converter %.2f, gear %.2f, closed throttle %.2f, locked residual %.2f, integration %.2f g\n",
              cycle.c_str(), g.plant_g, g.model_time_g, g.model_steps_g, g.standing_idle_g, g.restarts_g,
              g.rolling_engine_off_g, g.converter_g, g.gear_g, g.closed_throttle_g, g.locked_residual_g, g.integration_g);
  return g;
}

class EveryCycle : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryCycle, CausesAddUpToTheDifference) {
  const ModelGap g = gapOver(GetParam());
  const double causes = g.standing_idle_g + g.restarts_g + g.rolling_engine_off_g + g.converter_g + g.gear_g +
                        g.closed_throttle_g + g.locked_residual_g;
  EXPECT_NEAR(causes, g.plant_g - g.model_time_g, 1e-6 * g.plant_g);
  EXPECT_NEAR(g.integration_g, g.model_steps_g - g.model_time_g, 1e-9);
  EXPECT_GT(g.segments, 0);
}

// Where the plant and the model share the physics (converter locked, the plant's gear) they agree: what is left
// is the cold engine (none: the cycles start warm) and the plant's limits.
TEST_P(EveryCycle, LockedStepsAgreeWithinATenthOfAPercent) {
  const ModelGap g = gapOver(GetParam());
  EXPECT_LT(std::fabs(g.locked_residual_g), 1e-3 * g.plant_g);
}

// The DP's own integration (model::spatialStep over 10 m) along the plant's drive reads the plant's fuel within
// 2 % (measured: -1.3 % on US06 to +1.1 % on WLTC). Evaluated at the start speed, as the paper's kernel does,
// the engine's work in an acceleration is v_start / v_mean of the torque's and the co-simulated urban drive read
// 10 % low in that term alone.
TEST_P(EveryCycle, DpStepsReadThePlantsFuelWithinTwoPercent) {
  const ModelGap g = gapOver(GetParam());
  EXPECT_LT(std::fabs(g.model_steps_g - g.plant_g), 0.02 * g.plant_g);
}

INSTANTIATE_TEST_SUITE_P(Cycles, EveryCycle, ::testing::Values("ftp75", "hwfet", "us06", "udds", "wltc"));

}  // namespace
