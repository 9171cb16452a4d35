// Bad parameter files give one clear error naming the file, the key and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "params/vehicle_config.hpp"

namespace {

namespace fs = std::filesystem;

std::string defaultIniText() {
  std::ifstream in(eco::params::defaultVehicleIni());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default INI with the line starting with `key =` replaced by `replacement` (or removed if empty).
std::string withLine(const std::string& key, const std::string& replacement) {
  std::istringstream in(defaultIniText());
  std::string out, line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind(key + " =", 0) == 0) {
      found = true;
      if (!replacement.empty()) out += replacement + "\n";
      continue;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(found) << key;
  return out;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("eco_params_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// Loads text as an INI and returns the error message (fails the test if it loads).
std::string loadError(const std::string& name, const std::string& text) {
  const std::string path = writeTemp(name, text);
  try {
    eco::params::loadConfig(path);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "error does not name the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << name << " loaded without error";
  return "";
}

TEST(ParamsErrors, DefaultLoads) { EXPECT_NO_THROW(eco::params::loadConfig(eco::params::defaultVehicleIni())); }

TEST(ParamsErrors, UnknownKey) {
  const std::string msg = loadError("unknown.ini", defaultIniText() + "\n[body]\nmass_lb = 4000\n");
  EXPECT_NE(msg.find("unknown key 'body.mass_lb'"), std::string::npos) << msg;
}

TEST(ParamsErrors, NegativeMass) {
  const std::string msg = loadError("neg_mass.ini", withLine("mass_kg", "mass_kg = -1814"));
  EXPECT_NE(msg.find("body.mass_kg = -1814"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
}

TEST(ParamsErrors, SocWindowReversed) {
  const std::string text = withLine("soc_min", "soc_min = 0.85");
  const std::string msg = loadError("soc_reversed.ini", text);
  EXPECT_NE(msg.find("battery.soc_min = 0.85"), std::string::npos) << msg;
  EXPECT_NE(msg.find("reversed"), std::string::npos) << msg;
}

TEST(ParamsErrors, MissingKey) {
  const std::string msg = loadError("missing.ini", withLine("final_drive_ratio", ""));
  EXPECT_NE(msg.find("missing key 'driveline.final_drive_ratio'"), std::string::npos) << msg;
}

TEST(ParamsErrors, NotANumber) {
  const std::string msg = loadError("nan.ini", withLine("wheel_radius_m", "wheel_radius_m = 0.33m"));
  EXPECT_NE(msg.find("body.wheel_radius_m"), std::string::npos) << msg;
}

// Boost's error text would expand the value's own placeholder without end (params/option_error.hpp).
TEST(ParamsErrors, PlaceholderAsValueEndsInAnError) {
  const std::string msg = loadError("placeholder.ini", withLine("road_load_a_n", "road_load_a_n = %value%"));
  EXPECT_NE(msg.find("'%25value%25'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("road_load_a_n"), std::string::npos) << msg;
}

TEST(ParamsErrors, GearRatiosNotDecreasing) {
  const std::string msg =
      loadError("gears.ini", withLine("gear_ratios", "gear_ratios = 5.250 3.029 3.5 1.457 1.221 1.000 0.809 0.673"));
  EXPECT_NE(msg.find("driveline.gear_ratios = 3.5"), std::string::npos) << msg;
}

TEST(ParamsErrors, IdleFuelDisagreesWithMap) {
  const std::string msg = loadError("idle.ini", withLine("idle_fuel_gps", "idle_fuel_gps = 0.3"));
  EXPECT_NE(msg.find("engine.idle_fuel_gps"), std::string::npos) << msg;
}

TEST(ParamsErrors, Above60Volts) {
  const std::string msg = loadError("volts.ini", withLine("cells_series", "cells_series = 16"));
  EXPECT_NE(msg.find("battery.cells_series"), std::string::npos) << msg;
  EXPECT_NE(msg.find("60 V"), std::string::npos) << msg;
}

TEST(ParamsErrors, MissingDataFile) {
  const std::string path =
      writeTemp("nodata.ini", withLine("torque_converter", "torque_converter = transmission/nope.csv"));
  try {
    eco::params::loadConfig(path);
    ADD_FAILURE() << "loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("transmission/nope.csv"), std::string::npos) << e.what();
  }
}

TEST(ParamsErrors, MissingIniFile) {
  try {
    eco::params::loadConfig("/nonexistent/vehicle.ini");
    ADD_FAILURE() << "loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vehicle.ini"), std::string::npos) << e.what();
  }
}

}  // namespace
