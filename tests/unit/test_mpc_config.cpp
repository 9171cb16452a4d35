// The DP-MPC's options: declared once with real defaults, read from a command line, checked with errors that
// name the option, the value and the range, and carried through the MPC record unchanged.
#include <gtest/gtest.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpc/config.hpp"
#include "mpc/mpc_record.hpp"

namespace {

namespace po = boost::program_options;
using eco::mpc::DpMpcConfig;

DpMpcConfig parsed(const std::vector<std::string>& args) {
  DpMpcConfig c;
  po::options_description desc;
  c.addOptions(desc);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  po::notify(vm);
  return c;
}

std::string errorOf(const DpMpcConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MpcConfig, HelpShowsTheDefaultsTheControllerUses) {
  DpMpcConfig c;
  po::options_description desc;
  c.addOptions(desc);
  std::ostringstream help;
  help << desc;
  EXPECT_NE(help.str().find("--gamma arg (=auto)"), std::string::npos) << help.str();
  EXPECT_NE(help.str().find("--time-slack arg (=0.1)"), std::string::npos) << help.str();
  EXPECT_NE(help.str().find("--accel-max arg (=2.5)"), std::string::npos) << help.str();
  EXPECT_NE(help.str().find("--corridor-dp arg (=on)"), std::string::npos) << help.str();
  EXPECT_EQ(help.str().find("=-1"), std::string::npos) << help.str();
  // The defaults are the DP's own (gamma: until resolveGamma calibrates it).
  const eco::dp::DpSettings s = c.settings();
  EXPECT_EQ(s.gamma, eco::dp::DpSettings{}.gamma);
  EXPECT_EQ(s.accel_max_mps2, eco::dp::DpSettings{}.accel_max_mps2);
  EXPECT_EQ(s.yellow_decel_mps2, eco::dp::DpSettings{}.yellow_decel_mps2);
  EXPECT_EQ(errorOf(c), "");
}

TEST(MpcConfig, CommandLineSetsTheFields) {
  const DpMpcConfig c = parsed({"--gamma", "0.5", "--accel-max", "1.5", "--horizon-steps", "30", "--corridor-dp",
                                "off", "--grid", "coarse"});
  EXPECT_EQ(c.gamma, 0.5);
  EXPECT_EQ(c.accel_max_mps2, 1.5);
  EXPECT_EQ(c.horizon_steps, 30);
  EXPECT_FALSE(c.corridor_dp);
  EXPECT_EQ(c.grid, "coarse");
  EXPECT_EQ(c.settings().gamma, 0.5f);
  EXPECT_EQ(errorOf(c), "");
}

TEST(MpcConfig, GammaAutoIsCalibratedLater) {
  const DpMpcConfig c = parsed({"--gamma", "auto", "--time-slack", "0.1"});
  EXPECT_TRUE(c.gamma_auto);
  EXPECT_EQ(c.time_slack, 0.1);
  EXPECT_EQ(errorOf(c), "");
  EXPECT_TRUE(parsed({}).gamma_auto);  // the default
  EXPECT_EQ(parsed({}).time_slack, 0.1);
  EXPECT_FALSE(parsed({"--gamma", "0.8"}).gamma_auto);
  try {
    parsed({"--gamma", "0.5x"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--gamma '0.5x': expected auto or a number in [0, 1]");
  }
  EXPECT_EQ(errorOf(parsed({"--gamma", "auto", "--time-slack", "2"})),
            "--time-slack 2: expected a finite value in [0, 1]");
}

TEST(MpcConfig, BadValuesNameTheOptionTheValueAndTheRange) {
  EXPECT_EQ(errorOf(parsed({"--gamma", "nan"})), "--gamma nan: expected a finite value in [0, 1]");
  EXPECT_EQ(errorOf(parsed({"--accel-max", "3"})), "--accel-max 3: expected a finite value in (0, 2.5] m/s^2");
  EXPECT_EQ(errorOf(parsed({"--dd", "0.1"})), "--dd 0.1: expected a finite value in [0.5, 100] m");
  EXPECT_NE(errorOf(parsed({"--lookahead-steps", "80"})).find("--corridor-dp on (the default) and --lookahead-steps"),
            std::string::npos);
  EXPECT_NE(errorOf(parsed({"--backend", "gpu"})).find("backend 'gpu'"), std::string::npos);
  DpMpcConfig c;
  c.filter_decel_mps2 = -1.0;
  EXPECT_NE(errorOf(c).find("filter_decel_mps2 -1"), std::string::npos);
}

// The record's grid line carries the options as the DP used them (float), and reads back into the same struct.
TEST(MpcConfig, RecordCarriesTheOptions) {
  eco::mpcrec::Header h;
  h.config = parsed({"--gamma", "0.3", "--accel-max", "1.5", "--horizon-steps", "25", "--dd", "5", "--tf", "90",
                     "--corridor-margin", "2", "--late-cost", "4", "--grid", "coarse"});
  h.config.filter_decel_mps2 = 2.5;
  h.route.name = "r";
  h.route.length_m = 100.0f;
  h.route.dd_m = 5.0f;
  const std::string path = std::string(ECO_BINARY_DIR) + "/tests/mpc_config_record.mpc";
  {
    std::ofstream o(path);
    eco::mpcrec::writeHeader(o, h);
    eco::mpcrec::writeEnd(o, 0);
  }
  eco::mpcrec::Header r;
  std::vector<eco::mpcrec::Solve> solves;
  eco::mpcrec::read(path, &r, &solves);
  EXPECT_EQ(r.config.grid, "coarse");
  EXPECT_EQ(r.config.horizon_steps, 25);
  EXPECT_EQ(static_cast<float>(r.config.gamma), 0.3f);
  EXPECT_EQ(r.config.settings().gamma, h.config.settings().gamma);
  EXPECT_EQ(r.config.settings().accel_max_mps2, 1.5f);
  EXPECT_EQ(r.config.settings().yellow_decel_mps2, 2.5f);
  EXPECT_EQ(r.config.dd_m, 5.0);
  EXPECT_EQ(r.config.tf_s, 90.0);
  EXPECT_EQ(r.config.corridor_margin_s, 2.0);
  EXPECT_EQ(r.config.late_cost_per_s, 4.0);
  EXPECT_TRUE(r.config.corridor_dp);
  // A grid line whose option is out of range is refused with the record's line and the option's check.
  {
    std::ofstream o(path);
    h.config.gamma = 2.0;
    eco::mpcrec::writeHeader(o, h);
    eco::mpcrec::writeEnd(o, 0);
  }
  try {
    eco::mpcrec::read(path, &r, &solves);
    ADD_FAILURE() << "a record with gamma 2 was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2: grid line: --gamma 2: expected a finite value in [0, 1]"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// A corridor solve's trip times, the deadline and the reference trip's arrival (format 9), read back exactly, so
// that `mpc-replay` prices the trip's time as the run did.
TEST(MpcConfig, RecordCarriesTheCorridorSolvesTripTimes) {
  eco::mpcrec::Header h;
  h.config = parsed({"--grid", "coarse"});
  h.config.gamma_auto = false;
  h.route.name = "r";
  h.route.length_m = 100.0f;
  h.route.dd_m = 10.0f;
  const std::string path = std::string(ECO_BINARY_DIR) + "/tests/mpc_config_corridor.mpc";
  eco::mpcrec::CorridorSolve c;
  c.station = 2;
  c.t_s = 120.1;
  c.arrival_deadline_s = 574.71234567890123;
  c.reference_arrival_s = 553.01234567890123;
  {
    std::ofstream o(path);
    eco::mpcrec::writeHeader(o, h);
    eco::mpcrec::writeCorridor(o, c);
    eco::mpcrec::writeSolve(o, eco::mpcrec::Solve{});
    eco::mpcrec::writeEnd(o, 1);
  }
  eco::mpcrec::Header r;
  std::vector<eco::mpcrec::Solve> solves;
  eco::mpcrec::read(path, &r, &solves);
  ASSERT_EQ(solves.size(), 1u);
  ASSERT_EQ(solves[0].corridor_before.size(), 1u);
  EXPECT_EQ(solves[0].corridor_before[0].t_s, c.t_s);
  EXPECT_EQ(solves[0].corridor_before[0].arrival_deadline_s, c.arrival_deadline_s);
  EXPECT_EQ(solves[0].corridor_before[0].reference_arrival_s, c.reference_arrival_s);
  std::filesystem::remove(path);
}
