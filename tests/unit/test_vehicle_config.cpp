// The default parameter file loads into a physically consistent VehicleParams.
#include <gtest/gtest.h>

#include <cmath>

#include "model/vehicle_model.hpp"
#include "params/csv_table.hpp"
#include "params/vehicle_config.hpp"

namespace {

using eco::model::VehicleParams;

const VehicleParams& vehicle() {
  static const VehicleParams p = eco::params::loadVehicle(eco::params::defaultVehicleIni());
  return p;
}

TEST(VehicleConfig, BodyFromEpaRow) {
  const VehicleParams& p = vehicle();
  EXPECT_NEAR(p.mass_kg, 1814.37f, 0.01f);
  EXPECT_NEAR(p.road_load_a_n, 148.66f, 1e-3f);
  EXPECT_NEAR(p.road_load_b_n_per_mps, -1.2975f, 1e-3f);
  EXPECT_NEAR(p.road_load_c_n_per_mps2, 0.45073f, 1e-4f);
  EXPECT_EQ(p.n_gears, 8);
  EXPECT_NEAR(p.final_drive_ratio, 3.08f, 1e-6f);
}

// EPA row: top-gear engine speed per vehicle speed 26.8 rpm/mph.
TEST(VehicleConfig, TopGearNvMatchesEpa) {
  const VehicleParams& p = vehicle();
  const float mph_mps = 0.44704f;
  const float rpm = eco::model::turbineSpeed_radps(p, mph_mps, p.n_gears - 1) * 60.0f / (2.0f * 3.14159265f);
  EXPECT_NEAR(rpm, 26.8f, 0.268f);
}

TEST(VehicleConfig, EngineNear184kW350Nm) {
  const VehicleParams& p = vehicle();
  float peak_nm = 0.0f, peak_kw = 0.0f;
  for (int i = 0; i < p.eng_max_torque_nm.size(); ++i) {
    peak_nm = std::fmax(peak_nm, p.eng_max_torque_nm.y[i]);
    peak_kw = std::fmax(peak_kw, p.eng_max_torque_nm.y[i] * p.eng_max_torque_nm.x(i) / 1000.0f);
  }
  // Scaled L15B7 envelope at equal BMEP: lower than the B5's rated 350 N m / 184 kW, by what the
  // measured points reach; must still be a 2.0 L turbo class engine.
  EXPECT_GT(peak_nm, 280.0f);
  EXPECT_LT(peak_nm, 380.0f);
  EXPECT_GT(peak_kw, 150.0f);
  EXPECT_LT(peak_kw, 200.0f);
}

TEST(VehicleConfig, FuelMapMonotoneAndPositiveBelowWot) {
  const VehicleParams& p = vehicle();
  const auto& m = p.eng_fuel_rate_gps;
  for (int i = 0; i < m.sizeX(); ++i) {
    const float wot = p.eng_max_torque_nm.y[i];
    for (int j = 0; j < m.sizeY(); ++j) {
      if (m.y(j) > wot) break;
      EXPECT_GT(m.at(i, j), 0.0f) << "speed " << m.x(i) << " torque " << m.y(j);
      if (j > 0) {
        EXPECT_GE(m.at(i, j), m.at(i, j - 1)) << "speed " << m.x(i) << " torque " << m.y(j);
      }
    }
  }
}

// Best BSFC of a modern turbo engine is 220-240 g/kWh (the L15B7 points reach 223 g/kWh).
TEST(VehicleConfig, BestBsfcPlausible) {
  const VehicleParams& p = vehicle();
  float best = 1e9f;
  for (int i = 0; i < p.eng_fuel_rate_gps.sizeX(); ++i) {
    for (int j = 1; j < p.eng_fuel_rate_gps.sizeY(); ++j) {
      if (p.eng_fuel_rate_gps.y(j) > p.eng_max_torque_nm.y[i]) break;
      const float kw = p.eng_fuel_rate_gps.x(i) * p.eng_fuel_rate_gps.y(j) / 1000.0f;
      best = std::fmin(best, p.eng_fuel_rate_gps.at(i, j) * 3600.0f / kw);
    }
  }
  EXPECT_GT(best, 215.0f);
  EXPECT_LT(best, 240.0f);
}

TEST(VehicleConfig, BsgAbout12kW) {
  const VehicleParams& p = vehicle();
  float peak_w = 0.0f;
  for (int i = 0; i < p.bsg_max_torque_nm.size(); ++i) {
    peak_w = std::fmax(peak_w, p.bsg_max_torque_nm.y[i] * p.bsg_max_torque_nm.x(i));
    EXPECT_LE(p.bsg_min_torque_nm.y[i], 0.0f);
  }
  EXPECT_NEAR(peak_w, 12000.0f, 1000.0f);
}

TEST(VehicleConfig, Battery48VClass) {
  const VehicleParams& p = vehicle();
  const float ocv_mid = eco::model::lookup(p.bat_ocv_v, 0.5f);
  EXPECT_GT(ocv_mid, 44.0f);
  EXPECT_LT(ocv_mid, 52.0f);
  const float kwh = p.bat_capacity_as / 3600.0f * ocv_mid / 1000.0f;
  EXPECT_GT(kwh, 0.3f);
  EXPECT_LT(kwh, 0.8f);
  EXPECT_LT(p.soc_min, p.soc_max);
}

}  // namespace

namespace {

// The gridded map reproduces the measured ALPHA points it was built from (scaled to 1.969 L at equal
// BMEP): bilinear lookup between grid nodes, so not exactly, but within a few per cent.
TEST(VehicleConfig, FuelMapReproducesMeasuredPoints) {
  const VehicleParams& p = vehicle();
  const auto pts = eco::params::CsvTable::read(eco::params::defaultDataDir() +
                                               "/engine/epa_alpha_honda_L15B7_1p5L_turbo_fuel_points.csv");
  const double scale = 1.969 / 1.498;
  double sum_sq = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < pts.rows(); ++i) {
    const float w = static_cast<float>(pts.column("speed_radps")[i]);
    const float t = static_cast<float>(pts.column("torque_Nm")[i] * scale);
    const double measured = pts.column("fuel_rate_g_per_s")[i] * scale;
    const double rel = (eco::model::lookup(p.eng_fuel_rate_gps, w, t) - measured) / measured;
    sum_sq += rel * rel;
    worst = std::fmax(worst, std::fabs(rel));
  }
  EXPECT_LT(std::sqrt(sum_sq / pts.rows()), 0.03);
  EXPECT_LT(worst, 0.10);
}

}  // namespace
