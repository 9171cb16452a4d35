// Battery equivalent circuit: current from power by the quadratic, limits, coulomb counting, and
// the pack built from the cell file (13s2p Saft cells at 25 degC).
#include <gtest/gtest.h>

#include <cmath>

#include "model/battery.hpp"
#include "params/csv_table.hpp"
#include "params/vehicle_config.hpp"

namespace {

using eco::model::VehicleParams;

const VehicleParams& vehicle() {
  static const VehicleParams p = eco::params::loadVehicle(eco::params::defaultVehicleIni());
  return p;
}

// The current solves P = OCV I - R I^2 on both sides of zero.
TEST(Battery, CurrentSolvesTerminalPower) {
  const VehicleParams& p = vehicle();
  for (float soc : {0.3f, 0.5f, 0.8f}) {
    for (float power_w : {-7000.0f, -2000.0f, -1.0f, 0.0f, 1.0f, 350.0f, 5000.0f, 7000.0f}) {
      float i = 1e9f;
      ASSERT_TRUE(eco::model::batteryCurrent_a(p, soc, power_w, &i)) << soc << " " << power_w;
      const float ocv = eco::model::lookup(p.bat_ocv_v, soc);
      const float r = power_w >= 0.0f ? eco::model::lookup(p.bat_r_discharge_ohm, soc)
                                      : eco::model::lookup(p.bat_r_charge_ohm, soc);
      EXPECT_NEAR(ocv * i - r * i * i, power_w, 1e-3f * std::fabs(power_w) + 1e-3f) << soc << " " << power_w;
      EXPECT_EQ(i > 0.0f, power_w > 0.0f);
    }
  }
}

TEST(Battery, CurrentLimitsAndInfeasiblePower) {
  const VehicleParams& p = vehicle();
  float i = 0.0f;
  const float ocv = eco::model::lookup(p.bat_ocv_v, 0.5f);
  // Just above the discharge limit's power: refused, current still reported.
  EXPECT_FALSE(eco::model::batteryCurrent_a(p, 0.5f, ocv * p.bat_max_discharge_a, &i));
  EXPECT_GT(i, p.bat_max_discharge_a);
  // Beyond the circuit's maximum power OCV^2 / 4R: no real current.
  const float r = eco::model::lookup(p.bat_r_discharge_ohm, 0.5f);
  EXPECT_FALSE(eco::model::batteryCurrent_a(p, 0.5f, 1.01f * ocv * ocv / (4.0f * r), &i));
  EXPECT_FALSE(eco::model::batteryCurrent_a(p, 0.5f, -ocv * (p.bat_max_charge_a + 50.0f), &i));
}

TEST(Battery, CoulombCounting) {
  const VehicleParams& p = vehicle();
  EXPECT_NEAR(eco::model::socAfter(p, 0.5f, 100.0f, 10.0f), 0.5f - 1000.0f / p.bat_capacity_as, 1e-7f);
  EXPECT_NEAR(eco::model::socAfter(p, 0.5f, -100.0f, 10.0f), 0.5f + 1000.0f / p.bat_capacity_as, 1e-7f);
  EXPECT_EQ(eco::model::socAfter(p, 0.5f, 0.0f, 10.0f), 0.5f);
}

// Pack = 13 in series x 2 in parallel of the cell file's values at 25 degC.
TEST(Battery, PackFromCellFile) {
  const VehicleParams& p = vehicle();
  const auto cell = eco::params::CsvTable::read(eco::params::defaultDataDir() +
                                                "/battery/advisor_ESS_LI7_saft_liion_cell_ocv_resistance.csv");
  const auto& soc = cell.column("soc");
  const auto& temp = cell.column("temperature_C");
  int checked = 0;
  for (std::size_t k = 0; k < cell.rows(); ++k) {
    if (temp[k] != 25.0) continue;
    const float s = static_cast<float>(soc[k]);
    EXPECT_NEAR(eco::model::lookup(p.bat_ocv_v, s), 13.0 * cell.column("ocv_V")[k], 1e-3) << s;
    EXPECT_NEAR(eco::model::lookup(p.bat_r_discharge_ohm, s), 6.5 * cell.column("r_discharge_ohm")[k], 1e-6) << s;
    EXPECT_NEAR(eco::model::lookup(p.bat_r_charge_ohm, s), 6.5 * cell.column("r_charge_ohm")[k], 1e-6) << s;
    ++checked;
  }
  EXPECT_EQ(checked, 7);
  EXPECT_NEAR(p.bat_capacity_as, 2.0f * 25326.0f, 1.0f);
  for (int i = 1; i < p.bat_ocv_v.size(); ++i) EXPECT_GT(p.bat_ocv_v.y[i], p.bat_ocv_v.y[i - 1]);
}

}  // namespace
