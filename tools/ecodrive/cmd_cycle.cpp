// `ecodrive cycle`: drive the plant over a speed-vs-time cycle with the PI driver and the baseline
// energy management; print the summary table; with --out, write summary.json, trace.csv, the
// effective vehicle.ini and cycle.png. Files are written under temporary names and renamed only
// once all of them are complete, so a failed run never leaves a set of outputs that looks finished.
#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "option_check.hpp"
#include "output_dir.hpp"
#include "params/install_paths.hpp"
#include "params/vehicle_config.hpp"
#include "plant/cycle_runner.hpp"

namespace eco::cli {
namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

constexpr double kMphPerMps = 1.0 / 0.44704;
constexpr double kRadpsToRpm = 60.0 / (2.0 * 3.14159265358979);

void printTable(const plant::CycleSummary& s, const std::string& cycle, const std::string& ini, double eta) {
  std::printf("ecodrive cycle: %s   (vehicle %s)\n", cycle.c_str(), ini.c_str());
  std::printf("  %-34s %12.1f s\n", "duration", s.duration_s);
  std::printf("  %-34s %12.3f km\n", "distance", s.distance_m / 1000.0);
  std::printf("  %-34s %12.1f g\n", "fuel", s.fuel_g);
  std::printf("  %-34s %12.3f L/100 km\n", "fuel consumption", s.fuel_l_per_100km);
  std::printf("  %-34s %12.2f mpg (US)\n", "fuel economy", s.mpg);
  std::printf("  %-34s %12.4f\n", "SoC start", s.soc_start);
  std::printf("  %-34s %12.4f\n", "SoC end", s.soc_end);
  std::printf("  %-34s %12.1f kJ\n", "battery energy change", s.battery_energy_change_j / 1000.0);
  char label[64];
  std::snprintf(label, sizeof label, "SoC-corrected fuel (eta %.2f)", eta);
  std::printf("  %-34s %12.1f g  (%.3f L/100 km)\n", label, s.fuel_corrected_g, s.fuel_corrected_l_per_100km);
  std::printf("  %-34s %12.3f MJ\n", "positive wheel work", s.positive_wheel_work_j / 1e6);
  std::printf("  %-34s %12.3f m/s (%.2f mph)\n", "max |speed error|", s.max_speed_error_mps,
              s.max_speed_error_mps * kMphPerMps);
  std::printf("  %-34s %12.3f m/s (%.2f mph)\n", "max |speed error| where deliverable", s.max_speed_error_tracked_mps,
              s.max_speed_error_tracked_mps * kMphPerMps);
  std::printf("  %-34s %12.1f s\n", "time demand not met", s.time_demand_not_met_s);
  std::printf("  %-34s %12d\n", "engine restarts", s.engine_restarts);
  std::printf("  %-34s %12.1f s\n", "engine off", s.engine_off_time_s);
  std::printf("  %-34s %12.1f s\n", "fuel cut", s.fuel_cut_time_s);
  std::printf("  %-34s %12.1f kJ\n", "BSG regenerated (electrical)", s.regen_energy_j / 1000.0);
  std::printf("  %-34s %12.1f degC\n", "engine temperature start", s.engine_temp_start_c);
  std::printf("  %-34s %12.1f degC\n", "engine temperature end", s.engine_temp_end_c);
  std::printf("  %-34s %12.1f s\n", "warm-up (to the thermostat)", s.warm_up_s);
  std::printf("  %-34s %12.1f s\n", "engine kept on while cold", s.stop_inhibited_cold_s);
  std::printf("  %-34s %12.1f s\n", "key-off soak inside the test", s.soak_s);
  plant::printBalance(s.balance);
}

// --soak-temp-c: "warm" or a temperature; unset: the FTP's cold start for ftp75, warm otherwise.
plant::ThermalStart thermalStart(const std::string& soak, const std::string& cycle) {
  constexpr double kMinC = -30.0, kMaxC = 50.0;
  plant::ThermalStart st;
  if (soak.empty()) {
    if (cycle == "ftp75") st.engine_temp_c = st.ambient_c;  // 40 CFR 86: 20-30 degC soak before bag 1
    return st;
  }
  if (soak == "warm") return st;
  std::size_t used = 0;
  double t = 0.0;
  try {
    t = std::stod(soak, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != soak.size() || !(t >= kMinC && t <= kMaxC)) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g] degC", kMinC, kMaxC);
    throw std::runtime_error("--soak-temp-c " + soak + ": expected 'warm' or a temperature in " + range);
  }
  st.engine_temp_c = static_cast<float>(t);
  st.ambient_c = static_cast<float>(t);
  return st;
}

void writeSummaryJson(const std::string& path, const plant::CycleSummary& s, const std::string& cycle,
                      const std::string& cycle_path, const std::string& ini, double eta, bool rotating_mass) {
  nlohmann::ordered_json j = {
      {"cycle", cycle}, {"cycle_file", cycle_path}, {"vehicle_ini", ini}, {"rotating_mass", rotating_mass},
      {"duration_s", s.duration_s}, {"distance_m", s.distance_m}, {"fuel_g", s.fuel_g},
      {"fuel_l_per_100km", s.fuel_l_per_100km}, {"mpg", s.mpg}, {"soc_start", s.soc_start}, {"soc_end", s.soc_end},
      {"battery_energy_change_j", s.battery_energy_change_j}, {"soc_correction_efficiency", eta},
      {"fuel_corrected_g", s.fuel_corrected_g}, {"fuel_corrected_l_per_100km", s.fuel_corrected_l_per_100km},
      {"positive_wheel_work_mj", s.positive_wheel_work_j / 1e6}, {"max_speed_error_mps", s.max_speed_error_mps},
      {"max_speed_error_deliverable_mps", s.max_speed_error_tracked_mps},
      {"time_demand_not_met_s", s.time_demand_not_met_s}, {"engine_restarts", s.engine_restarts},
      {"engine_off_s", s.engine_off_time_s}, {"fuel_cut_s", s.fuel_cut_time_s}, {"bsg_regenerated_j", s.regen_energy_j},
      {"engine_temp_start_c", s.engine_temp_start_c}, {"engine_temp_end_c", s.engine_temp_end_c},
      {"warm_up_s", s.warm_up_s}, {"engine_on_cold_s", s.stop_inhibited_cold_s}, {"soak_s", s.soak_s}};
  nlohmann::ordered_json& balance = j["energy_balance"] = nlohmann::ordered_json::object();
  for (const plant::BalanceRow& r : plant::balanceRows(s.balance)) balance[r.key] = r.value_j;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  // Bytes that are not UTF-8 (in a file name) become U+FFFD rather than failing the write.
  f << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  if (!f) throw std::runtime_error(path + ": write failed");
}

void writeTraceCsv(const std::string& path, const std::vector<plant::TraceRow>& trace) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f << "time_s,target_mps,speed_mps,accel_mps2,distance_m,gear,tc_locked,engine_on,engine_speed_rpm,"
       "engine_torque_nm,bsg_torque_nm,fuel_rate_gps,fuel_cum_g,battery_current_a,soc,wheel_force_n,brake_force_n\n";
  char line[512];
  for (const auto& r : trace) {
    const auto& o = r.step;
    std::snprintf(line, sizeof line, "%.2f,%.4f,%.4f,%.4f,%.2f,%d,%d,%d,%.1f,%.3f,%.3f,%.5f,%.4f,%.3f,%.6f,%.2f,%.2f\n",
                  r.time_s, r.target_mps, r.speed_mps, o.accel_mps2, r.distance_m, o.gear + 1, o.tc_locked ? 1 : 0,
                  o.engine_on ? 1 : 0, o.engine_speed_radps * kRadpsToRpm, o.engine_torque_nm, o.bsg_torque_nm,
                  o.fuel_rate_gps, r.fuel_cum_g, o.battery_current_a, o.soc, o.wheel_force_n, o.brake_force_n);
    f << line;
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

const std::vector<std::string>& outputNames() {
  static const std::vector<std::string> names = {"trace.csv", "summary.json", "vehicle.ini", "cycle.png"};
  return names;
}

void clearOutputs(const fs::path& dir) {
  for (const auto& n : outputNames()) removeOutput(dir / n);
}

// Writes the outputs under temporary names in dir, then renames them; on failure removes them.
void writeOutputs(const fs::path& dir, const plant::CycleResult& res, const std::string& cycle,
                  const std::string& cycle_path, const std::string& ini, double eta, bool rotating_mass, bool plot) {
  fs::create_directories(dir);
  const std::vector<std::string>& names = outputNames();
  auto tmp = [&](const std::string& n) { return (dir / ("." + n + ".partial")).string(); };
  try {
    writeTraceCsv(tmp("trace.csv"), res.trace);
    writeSummaryJson(tmp("summary.json"), res.summary, cycle, cycle_path, ini, eta, rotating_mass);
    fs::copy_file(ini, tmp("vehicle.ini"), fs::copy_options::overwrite_existing);
    if (plot) {
      const char* py = std::getenv("ECO_PYTHON");
      const std::string script = params::shippedPath("tools", ECO_TOOLS_DIR) + "/plot_cycle.py";
      const std::string cmd = std::string(py ? py : "/usr/bin/python3") + " '" + script + "' '" + tmp("trace.csv") +
                              "' '" + tmp("cycle.png") + "' --title '" + cycle + "'";
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plot failed: " + cmd);
    }
    for (const auto& n : names) {
      if (n == "cycle.png" && !plot) continue;
      fs::rename(tmp(n), dir / n);
    }
  } catch (...) {
    for (const auto& n : names) fs::remove(tmp(n));
    throw;
  }
}

}  // namespace

int runCycle(const Args& args) {
  std::string cycle_name, out_dir, soak, ini = params::defaultVehicleIni();
  double soc_start = 0.0;
  po::options_description desc("ecodrive cycle options");
  desc.add_options()("help,h", "this help")(
      "cycle", po::value(&cycle_name)->required(),
      "ftp75 | hwfet | us06 | udds | wltc (class 3b) | FILE (CSV with header time_s,speed_mps)")(
      "out", po::value(&out_dir), "write summary.json, trace.csv, vehicle.ini and cycle.png into this folder")(
      "config", po::value(&ini), "vehicle parameter file (default config/vehicle.ini)")(
      "no-rotating-mass", "rotating_mass_factor = 1 (for the wheel-work check against the EPA road load)")(
      "soc-start", po::value(&soc_start), "initial SoC (default: the EMS target, ems.soc_target)")(
      "soak-temp-c", po::value(&soak),
      "engine and cell temperature of the soak before the test [degC], or 'warm' (default: 25 for ftp75, "
      "the FTP's 20-30 degC cold start, bag 3 after its 10-minute hot soak; warm for the other cycles)")(
      "no-plot", "with --out: skip cycle.png (no matplotlib needed)");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive cycle --cycle NAME|FILE [--out DIR] [--config INI] [--no-rotating-mass] "
                 "[--soak-temp-c T|warm]\n"
              << desc << "\n";
    return 0;
  }
  po::notify(vm);
  const plant::ThermalStart start = thermalStart(soak, cycle_name);
  // The options are good (--help and a bad option leave the folder alone); from here a failed run must not
  // leave an earlier run's set behind looking like its own.
  std::unique_ptr<OutputLock> lock;
  if (!out_dir.empty()) {
    lock = std::make_unique<OutputLock>(out_dir, "cycle");
    clearOutputs(out_dir);
  }

  params::VehicleConfig cfg = params::loadConfig(ini);
  const bool rotating_mass = !vm.count("no-rotating-mass");
  if (!rotating_mass) cfg.vehicle.rotating_mass_factor = 1.0f;
  if (!vm.count("soc-start")) soc_start = cfg.ems.soc_target;
  requireRange("--soc-start", soc_start, cfg.vehicle.soc_min, cfg.vehicle.soc_max, "(the SoC window of the vehicle)");
  const plant::DriveCycle cycle = plant::loadDriveCycle(cycle_name, params::defaultDataDir());
  const plant::CycleResult res = plant::runDriveCycle(cfg, cycle, static_cast<float>(soc_start), start);
  const double eta = cfg.plant.soc_correction_efficiency;
  printTable(res.summary, cycle_name, ini, eta);
  if (!out_dir.empty()) {
    writeOutputs(out_dir, res, cycle_name, cycle.path, ini, eta, rotating_mass, !vm.count("no-plot"));
    std::printf("wrote %s/{summary.json,trace.csv,vehicle.ini%s}\n", out_dir.c_str(),
                vm.count("no-plot") ? "" : ",cycle.png");
  }
  return 0;
}

}  // namespace eco::cli
