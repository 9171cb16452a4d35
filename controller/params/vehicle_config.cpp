#include "params/vehicle_config.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "params/input_file.hpp"
#include "params/install_paths.hpp"
#include "params/maps.hpp"
#include "params/option_error.hpp"

namespace eco::params {
namespace po = boost::program_options;
namespace {

constexpr double kRpmToRadps = 2.0 * M_PI / 60.0;

// The INI's values as read, before conversion to SI and to the model's tables.
struct RawConfig {
  std::string engine_fuel_points, engine_closed_throttle, bsg_efficiency, bsg_torque_limits, battery_cell,
      battery_capacity, torque_converter;
  double mass_kg, rotating_mass_factor, road_load_a_n, road_load_b, road_load_c, wheel_radius_m, gravity_mps2;
  std::string gear_ratios;
  double final_drive_ratio, gearbox_efficiency, gearbox_spin_loss_nm, upshift_light_rpm, upshift_min_after_rpm,
      upshift_full_rpm, upshift_load_knee, shift_hysteresis_mps, tc_lockup_speed_mps;
  double source_displacement_l, ct_source_displacement_l, displacement_l, map_speed_min_rpm, map_speed_max_rpm,
      idle_speed_rpm, max_speed_rpm, min_fire_speed_rpm, idle_fuel_gps, restart_fuel_g, eng_inertia_kgm2,
      fuel_lhv_mj_per_kg, fuel_density_g_per_l;
  double bsg_speed_scale, bsg_torque_scale, bsg_loss_scale, bsg_belt_ratio, bsg_max_speed_rpm;
  double bat_temperature_c, bat_max_discharge_a, bat_max_charge_a, soc_min, soc_max;
  int cells_series, cells_parallel;
  double aux_power_w;
  double kp_per_s, ki_per_s2, integral_limit_m;
  double soc_target, cs_gain_w_per_soc, cs_max_power_w, assist_load_fraction, assist_soc_min, start_stop_speed_mps,
      start_stop_soc_min;
  double step_s, soc_correction_efficiency;
  double th_thermostat_c, th_specific_heat, th_mass_per_kw, th_exhaust_low, th_exhaust_high, th_conductance,
      th_kv40, th_kv100, th_exponent, th_rubbing_share, th_start_stop_min_c;
};

// Registers required keys of the INI on one options_description.
class KeyAdder {
 public:
  explicit KeyAdder(po::options_description* d) : d_(d) {}
  template <class T>
  void operator()(const char* key, T* v) const {
    d_->add_options()(key, po::value(v)->required());
  }

 private:
  po::options_description* d_;
};

void describeFilesBodyDriveline(const KeyAdder& key, RawConfig* r) {
  key("files.engine_fuel_points", &r->engine_fuel_points);
  key("files.engine_closed_throttle", &r->engine_closed_throttle);
  key("files.bsg_efficiency", &r->bsg_efficiency);
  key("files.bsg_torque_limits", &r->bsg_torque_limits);
  key("files.battery_cell", &r->battery_cell);
  key("files.battery_capacity", &r->battery_capacity);
  key("files.torque_converter", &r->torque_converter);
  key("body.mass_kg", &r->mass_kg);
  key("body.rotating_mass_factor", &r->rotating_mass_factor);
  key("body.road_load_a_n", &r->road_load_a_n);
  key("body.road_load_b_n_per_mps", &r->road_load_b);
  key("body.road_load_c_n_per_mps2", &r->road_load_c);
  key("body.wheel_radius_m", &r->wheel_radius_m);
  key("body.gravity_mps2", &r->gravity_mps2);
  key("driveline.gear_ratios", &r->gear_ratios);
  key("driveline.final_drive_ratio", &r->final_drive_ratio);
  key("driveline.gearbox_efficiency", &r->gearbox_efficiency);
  key("driveline.gearbox_spin_loss_nm", &r->gearbox_spin_loss_nm);
  key("driveline.upshift_light_rpm", &r->upshift_light_rpm);
  key("driveline.upshift_min_after_rpm", &r->upshift_min_after_rpm);
  key("driveline.upshift_full_rpm", &r->upshift_full_rpm);
  key("driveline.upshift_load_knee", &r->upshift_load_knee);
  key("driveline.shift_hysteresis_mps", &r->shift_hysteresis_mps);
  key("driveline.tc_lockup_speed_mps", &r->tc_lockup_speed_mps);
}

void describeEngineBsgBattery(const KeyAdder& key, RawConfig* r) {
  key("engine.source_displacement_l", &r->source_displacement_l);
  key("engine.closed_throttle_source_displacement_l", &r->ct_source_displacement_l);
  key("engine.displacement_l", &r->displacement_l);
  key("engine.map_speed_min_rpm", &r->map_speed_min_rpm);
  key("engine.map_speed_max_rpm", &r->map_speed_max_rpm);
  key("engine.idle_speed_rpm", &r->idle_speed_rpm);
  key("engine.max_speed_rpm", &r->max_speed_rpm);
  key("engine.min_fire_speed_rpm", &r->min_fire_speed_rpm);
  key("engine.idle_fuel_gps", &r->idle_fuel_gps);
  key("engine.restart_fuel_g", &r->restart_fuel_g);
  key("engine.inertia_kgm2", &r->eng_inertia_kgm2);
  key("engine.fuel_lhv_mj_per_kg", &r->fuel_lhv_mj_per_kg);
  key("engine.fuel_density_g_per_l", &r->fuel_density_g_per_l);
  key("bsg.speed_scale", &r->bsg_speed_scale);
  key("bsg.torque_scale", &r->bsg_torque_scale);
  key("bsg.loss_scale", &r->bsg_loss_scale);
  key("bsg.belt_ratio", &r->bsg_belt_ratio);
  key("bsg.max_speed_rpm", &r->bsg_max_speed_rpm);
  key("battery.temperature_c", &r->bat_temperature_c);
  key("battery.cells_series", &r->cells_series);
  key("battery.cells_parallel", &r->cells_parallel);
  key("battery.max_discharge_a", &r->bat_max_discharge_a);
  key("battery.max_charge_a", &r->bat_max_charge_a);
  key("battery.soc_min", &r->soc_min);
  key("battery.soc_max", &r->soc_max);
  key("electrical.aux_power_w", &r->aux_power_w);
}

void describeControlThermal(const KeyAdder& key, RawConfig* r) {
  key("driver.kp_per_s", &r->kp_per_s);
  key("driver.ki_per_s2", &r->ki_per_s2);
  key("driver.integral_limit_m", &r->integral_limit_m);
  key("ems.soc_target", &r->soc_target);
  key("ems.cs_gain_w_per_soc", &r->cs_gain_w_per_soc);
  key("ems.cs_max_power_w", &r->cs_max_power_w);
  key("ems.assist_load_fraction", &r->assist_load_fraction);
  key("ems.assist_soc_min", &r->assist_soc_min);
  key("ems.start_stop_speed_mps", &r->start_stop_speed_mps);
  key("ems.start_stop_soc_min", &r->start_stop_soc_min);
  key("simulation.step_s", &r->step_s);
  key("accounting.soc_correction_efficiency", &r->soc_correction_efficiency);
  key("thermal.thermostat_c", &r->th_thermostat_c);
  key("thermal.specific_heat_j_per_kg_k", &r->th_specific_heat);
  key("thermal.mass_per_kw_kg", &r->th_mass_per_kw);
  key("thermal.exhaust_fraction_low_speed", &r->th_exhaust_low);
  key("thermal.exhaust_fraction_high_speed", &r->th_exhaust_high);
  key("thermal.ambient_conductance_w_per_k", &r->th_conductance);
  key("thermal.oil_kv40_cst", &r->th_kv40);
  key("thermal.oil_kv100_cst", &r->th_kv100);
  key("thermal.friction_viscosity_exponent", &r->th_exponent);
  key("thermal.rubbing_share", &r->th_rubbing_share);
  key("thermal.start_stop_min_c", &r->th_start_stop_min_c);
}

// Every key of the INI, each bound to its field of *r.
po::options_description describe(RawConfig* r) {
  po::options_description d("vehicle parameter file");
  const KeyAdder key(&d);
  describeFilesBodyDriveline(key, r);
  describeEngineBsgBattery(key, r);
  describeControlThermal(key, r);
  return d;
}

// Checks of one file's values; every failure names the file, the key, the value and the expectation.
class Checker {
 public:
  explicit Checker(std::string path) : path_(std::move(path)) {}
  void range(const char* key, double v, double lo, double hi, const char* unit) const {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << "expected " << lo << " <= value <= " << hi << " " << unit;
      fail(key, v, s.str());
    }
  }
  void require(bool ok, const char* key, double v, const std::string& expected) const {
    if (!ok) fail(key, v, "expected " + expected);
  }
  [[noreturn]] void fail(const char* key, double v, const std::string& expected) const {
    std::ostringstream s;
    s << path_ << ": " << key << " = " << v << ": " << expected;
    throw std::runtime_error(s.str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<double> parseList(const Checker& c, const char* key, const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v)) {
      throw std::runtime_error(c.path() + ": " + key + ": '" + tok +
                               "' is not a number (expected a space-separated list)");
    }
    out.push_back(v);
  }
  return out;
}

RawConfig readIni(const std::string& path) {
  std::ifstream in = openInputFile(path, "a vehicle parameter file (INI)", std::uintmax_t{1} << 20);
  RawConfig r{};
  const po::options_description desc = describe(&r);
  po::variables_map vm;
  try {
    po::store(po::parse_config_file(in, desc, /*allow_unregistered=*/false), vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    throw std::runtime_error(path + ": unknown key '" + e.get_option_name() + "' (not a vehicle parameter; typo?)");
  } catch (const po::required_option& e) {
    throw std::runtime_error(path + ": missing key '" + e.get_option_name() + "' (every parameter must be given)");
  } catch (const po::error& e) {
    throw std::runtime_error(path + ": " + errorText(e));
  }
  return r;
}

// The engine's lumped thermal parameters; the heat capacity scales with the map's peak power.
plant::ThermalParams thermalParams(const RawConfig& r, const Checker& c, const model::VehicleParams& p,
                                   double map_min_radps, double map_max_radps) {
  c.range("thermal.thermostat_c", r.th_thermostat_c, 60.0, 120.0, "degC");
  c.range("thermal.specific_heat_j_per_kg_k", r.th_specific_heat, 100.0, 5000.0, "J/(kg K)");
  c.range("thermal.mass_per_kw_kg", r.th_mass_per_kw, 0.1, 10.0, "kg/kW");
  c.range("thermal.exhaust_fraction_low_speed", r.th_exhaust_low, 0.0, 0.9, "");
  c.range("thermal.exhaust_fraction_high_speed", r.th_exhaust_high, 0.0, 0.9, "");
  c.range("thermal.ambient_conductance_w_per_k", r.th_conductance, 0.0, 1000.0, "W/K");
  c.require(r.th_kv100 > 1.0 && r.th_kv40 > r.th_kv100 && r.th_kv40 < 1000.0, "thermal.oil_kv40_cst", r.th_kv40,
            "oil_kv100_cst (> 1) < value < 1000 cSt (the oil thins as it warms)");
  c.range("thermal.friction_viscosity_exponent", r.th_exponent, 0.0, 1.0, "");
  c.range("thermal.rubbing_share", r.th_rubbing_share, 0.0, 1.0, "");
  c.require(r.th_start_stop_min_c < r.th_thermostat_c, "thermal.start_stop_min_c", r.th_start_stop_min_c,
            "a temperature below thermal.thermostat_c");
  double max_power_w = 0.0;
  for (int i = 0; i < p.eng_max_torque_nm.size(); ++i)
    max_power_w = std::max(max_power_w, double(p.eng_max_torque_nm.x(i)) * p.eng_max_torque_nm.y[i]);
  // Walther through the two points: log10 log10(nu + 0.7) = A - B log10(T [K]).
  auto ll = [](double nu) { return std::log10(std::log10(nu + 0.7)); };
  const double l40 = std::log10(313.15), l100 = std::log10(373.15);
  const double b = (ll(r.th_kv40) - ll(r.th_kv100)) / (l100 - l40);
  plant::ThermalParams th{};
  th.heat_capacity_j_per_k = static_cast<float>(r.th_specific_heat * r.th_mass_per_kw * max_power_w / 1000.0);
  th.thermostat_c = static_cast<float>(r.th_thermostat_c);
  th.exhaust_fraction_low = static_cast<float>(r.th_exhaust_low);
  th.exhaust_fraction_high = static_cast<float>(r.th_exhaust_high);
  th.map_speed_min_radps = static_cast<float>(map_min_radps);
  th.map_speed_max_radps = static_cast<float>(map_max_radps);
  th.ambient_conductance_w_per_k = static_cast<float>(r.th_conductance);
  th.walther_a = static_cast<float>(ll(r.th_kv40) + b * l40);
  th.walther_b = static_cast<float>(b);
  th.friction_viscosity_exponent = static_cast<float>(r.th_exponent);
  th.rubbing_share = static_cast<float>(r.th_rubbing_share);
  th.start_stop_min_c = static_cast<float>(r.th_start_stop_min_c);
  return th;
}

void loadBody(const RawConfig& r, const Checker& c, model::VehicleParams* p) {
  c.range("body.mass_kg", r.mass_kg, 300.0, 10000.0, "kg");
  c.range("body.rotating_mass_factor", r.rotating_mass_factor, 1.0, 1.5, "(1 = rotating mass off)");
  c.range("body.road_load_a_n", r.road_load_a_n, 0.0, 2000.0, "N");
  c.range("body.road_load_b_n_per_mps", r.road_load_b, -50.0, 50.0, "N/(m/s)");
  c.range("body.road_load_c_n_per_mps2", r.road_load_c, 0.0, 5.0, "N/(m/s)^2");
  c.range("body.wheel_radius_m", r.wheel_radius_m, 0.15, 0.6, "m");
  c.range("body.gravity_mps2", r.gravity_mps2, 9.7, 9.9, "m/s^2");
  p->mass_kg = static_cast<float>(r.mass_kg);
  p->rotating_mass_factor = static_cast<float>(r.rotating_mass_factor);
  p->road_load_a_n = static_cast<float>(r.road_load_a_n);
  p->road_load_b_n_per_mps = static_cast<float>(r.road_load_b);
  p->road_load_c_n_per_mps2 = static_cast<float>(r.road_load_c);
  p->wheel_radius_m = static_cast<float>(r.wheel_radius_m);
  p->gravity_mps2 = static_cast<float>(r.gravity_mps2);
}

// The engine: limits, fuel and the maps (fuel, closed throttle, WOT), checked against each other.
void loadEngine(const RawConfig& r, const Checker& c, const std::string& data_dir, model::VehicleParams* p) {
  c.range("engine.source_displacement_l", r.source_displacement_l, 0.5, 8.0, "L");
  c.range("engine.closed_throttle_source_displacement_l", r.ct_source_displacement_l, 0.5, 8.0, "L");
  c.range("engine.displacement_l", r.displacement_l, 0.5, 8.0, "L");
  c.range("engine.idle_speed_rpm", r.idle_speed_rpm, 400.0, 1500.0, "rpm");
  c.require(r.max_speed_rpm > r.idle_speed_rpm + 1000.0 && r.max_speed_rpm <= 10000.0, "engine.max_speed_rpm",
            r.max_speed_rpm, "idle_speed_rpm + 1000 < value <= 10000 rpm");
  c.require(r.min_fire_speed_rpm >= r.idle_speed_rpm && r.min_fire_speed_rpm < r.max_speed_rpm,
            "engine.min_fire_speed_rpm", r.min_fire_speed_rpm, "idle_speed_rpm <= value < max_speed_rpm");
  c.require(r.map_speed_min_rpm > 0.0 && r.map_speed_min_rpm <= r.idle_speed_rpm, "engine.map_speed_min_rpm",
            r.map_speed_min_rpm, "0 < value <= idle_speed_rpm (the map must cover idle)");
  c.require(r.map_speed_max_rpm >= r.max_speed_rpm && r.map_speed_max_rpm <= 1.5 * r.max_speed_rpm,
            "engine.map_speed_max_rpm", r.map_speed_max_rpm,
            "max_speed_rpm <= value <= 1.5 x max_speed_rpm (the map covers the speed range with fine cells)");
  c.range("engine.idle_fuel_gps", r.idle_fuel_gps, 0.01, 2.0, "g/s");
  c.range("engine.restart_fuel_g", r.restart_fuel_g, 0.0, 5.0, "g");
  c.range("engine.inertia_kgm2", r.eng_inertia_kgm2, 0.01, 2.0, "kg m^2");
  c.range("engine.fuel_lhv_mj_per_kg", r.fuel_lhv_mj_per_kg, 20.0, 60.0, "MJ/kg");
  c.range("engine.fuel_density_g_per_l", r.fuel_density_g_per_l, 600.0, 900.0, "g/L");
  p->eng_idle_speed_radps = static_cast<float>(r.idle_speed_rpm * kRpmToRadps);
  p->eng_max_speed_radps = static_cast<float>(r.max_speed_rpm * kRpmToRadps);
  p->eng_min_fire_speed_radps = static_cast<float>(r.min_fire_speed_rpm * kRpmToRadps);
  p->eng_idle_fuel_gps = static_cast<float>(r.idle_fuel_gps);
  p->eng_restart_fuel_g = static_cast<float>(r.restart_fuel_g);
  p->eng_inertia_kgm2 = static_cast<float>(r.eng_inertia_kgm2);
  p->fuel_lhv_j_per_g = static_cast<float>(r.fuel_lhv_mj_per_kg * 1e3);
  p->fuel_density_g_per_l = static_cast<float>(r.fuel_density_g_per_l);
  fillEngineMaps({data_dir + "/" + r.engine_fuel_points, r.source_displacement_l,
                  data_dir + "/" + r.engine_closed_throttle, r.ct_source_displacement_l, r.displacement_l,
                  r.map_speed_min_rpm * kRpmToRadps, r.map_speed_max_rpm * kRpmToRadps},
                 p);
  // The idle fuel is the map's value at idle and no load; a disagreement means the INI and the map drifted.
  const double map_idle_gps = lookup(p->eng_fuel_rate_gps, p->eng_idle_speed_radps, 0.0f);
  c.require(std::fabs(r.idle_fuel_gps - map_idle_gps) <= 0.05 * map_idle_gps, "engine.idle_fuel_gps", r.idle_fuel_gps,
            "within 5 % of the gridded fuel map at idle speed and 0 N m (" + std::to_string(map_idle_gps) + " g/s)");
  const float idle_max_nm = lookup(p->eng_max_torque_nm, p->eng_idle_speed_radps);
  c.require(idle_max_nm > 0.0f, "engine.idle_speed_rpm", r.idle_speed_rpm,
            "an idle speed where the engine map has a positive WOT torque");
}

// Gears, final drive, losses and the shift lines derived from the upshift speeds; the torque converter.
void loadDriveline(const RawConfig& r, const Checker& c, const std::string& data_dir, model::VehicleParams* p) {
  const std::vector<double> ratios = parseList(c, "driveline.gear_ratios", r.gear_ratios);
  c.require(!ratios.empty() && ratios.size() <= static_cast<std::size_t>(model::kMaxGears), "driveline.gear_ratios",
            static_cast<double>(ratios.size()), "1 to " + std::to_string(model::kMaxGears) + " gear ratios");
  for (std::size_t g = 0; g < ratios.size(); ++g) {
    c.require(ratios[g] > 0.2 && ratios[g] < 10.0, "driveline.gear_ratios", ratios[g], "each ratio in (0.2, 10)");
    c.require(g == 0 || ratios[g] < ratios[g - 1], "driveline.gear_ratios", ratios[g],
              "ratios strictly decreasing from first to top gear");
  }
  c.range("driveline.final_drive_ratio", r.final_drive_ratio, 1.0, 8.0, "");
  c.require(r.gearbox_efficiency > 0.5 && r.gearbox_efficiency <= 1.0, "driveline.gearbox_efficiency",
            r.gearbox_efficiency, "0.5 < value <= 1");
  c.range("driveline.gearbox_spin_loss_nm", r.gearbox_spin_loss_nm, 0.0, 30.0, "N m");
  c.require(r.upshift_light_rpm > r.idle_speed_rpm && r.upshift_light_rpm < r.upshift_full_rpm,
            "driveline.upshift_light_rpm", r.upshift_light_rpm, "idle_speed_rpm < value < upshift_full_rpm");
  c.require(r.upshift_min_after_rpm >= r.idle_speed_rpm && r.upshift_min_after_rpm < r.upshift_light_rpm,
            "driveline.upshift_min_after_rpm", r.upshift_min_after_rpm, "idle_speed_rpm <= value < upshift_light_rpm");
  c.require(r.upshift_full_rpm <= r.max_speed_rpm, "driveline.upshift_full_rpm", r.upshift_full_rpm,
            "value <= engine.max_speed_rpm");
  c.range("driveline.tc_lockup_speed_mps", r.tc_lockup_speed_mps, 0.0, 30.0, "m/s");
  c.range("driveline.upshift_load_knee", r.upshift_load_knee, 0.0, 0.9, "(load fraction)");
  p->shift_load_knee = static_cast<float>(r.upshift_load_knee);
  p->n_gears = static_cast<int>(ratios.size());
  p->final_drive_ratio = static_cast<float>(r.final_drive_ratio);
  p->gearbox_efficiency = static_cast<float>(r.gearbox_efficiency);
  p->gearbox_spin_loss_nm = static_cast<float>(r.gearbox_spin_loss_nm);
  for (int g = 0; g < model::kMaxGears; ++g) {
    p->gear_ratio[g] = g < p->n_gears ? static_cast<float>(ratios[g]) : 0.0f;
    p->shift_up_light_mps[g] = 0.0f;
    p->shift_up_full_mps[g] = 0.0f;
  }
  // Upshift g -> g+1 at the vehicle speed where the engine in g reaches the upshift speed; at light
  // load not before the engine would run at least upshift_min_after_rpm in g+1 (no lugging).
  auto speedAt = [&](double rpm, int g) {
    return rpm * kRpmToRadps * r.wheel_radius_m / (ratios[g] * r.final_drive_ratio);
  };
  double min_gap_mps = 1e9;
  for (int g = 0; g + 1 < p->n_gears; ++g) {
    const double light = std::max(speedAt(r.upshift_light_rpm, g), speedAt(r.upshift_min_after_rpm, g + 1));
    const double full = speedAt(r.upshift_full_rpm, g);
    c.require(light < full, "driveline.upshift_light_rpm", r.upshift_light_rpm,
              "light-load upshift below the full-load one in every gear (gear " + std::to_string(g + 1) + ")");
    p->shift_up_light_mps[g] = static_cast<float>(light);
    p->shift_up_full_mps[g] = static_cast<float>(full);
    min_gap_mps = std::min(min_gap_mps, g == 0 ? light : light - p->shift_up_light_mps[g - 1]);
  }
  c.require(r.shift_hysteresis_mps > 0.0 && r.shift_hysteresis_mps < min_gap_mps, "driveline.shift_hysteresis_mps",
            r.shift_hysteresis_mps,
            "0 < value < the smallest gap between light-load upshift lines (" + std::to_string(min_gap_mps) + " m/s)");
  p->shift_hysteresis_mps = static_cast<float>(r.shift_hysteresis_mps);
  p->tc_lockup_speed_mps = static_cast<float>(r.tc_lockup_speed_mps);
  fillTorqueConverter(data_dir + "/" + r.torque_converter, p);
}

void loadBsg(const RawConfig& r, const Checker& c, const std::string& data_dir, model::VehicleParams* p) {
  c.range("bsg.speed_scale", r.bsg_speed_scale, 0.2, 5.0, "");
  c.range("bsg.torque_scale", r.bsg_torque_scale, 0.05, 5.0, "");
  c.range("bsg.loss_scale", r.bsg_loss_scale, 0.5, 5.0, "(1 = the source map's losses)");
  c.range("bsg.belt_ratio", r.bsg_belt_ratio, 1.0, 5.0, "");
  c.require(r.bsg_max_speed_rpm >= r.bsg_belt_ratio * r.max_speed_rpm && r.bsg_max_speed_rpm <= 30000.0,
            "bsg.max_speed_rpm", r.bsg_max_speed_rpm, "belt_ratio x engine.max_speed_rpm <= value <= 30000 rpm");
  p->bsg_belt_ratio = static_cast<float>(r.bsg_belt_ratio);
  p->bsg_max_speed_radps = static_cast<float>(r.bsg_max_speed_rpm * kRpmToRadps);
  fillBsgMaps({data_dir + "/" + r.bsg_efficiency, data_dir + "/" + r.bsg_torque_limits, r.bsg_speed_scale,
               r.bsg_torque_scale, r.bsg_loss_scale, r.bsg_max_speed_rpm * kRpmToRadps},
              p);
}

// The pack (its cells from the data maps), its current limits and SoC window; the auxiliary load.
void loadBattery(const RawConfig& r, const Checker& c, const std::string& data_dir, model::VehicleParams* p) {
  c.range("battery.cells_series", r.cells_series, 1, 100, "cells");
  c.range("battery.cells_parallel", r.cells_parallel, 1, 20, "strings");
  c.require(r.soc_min >= 0.0 && r.soc_min < r.soc_max, "battery.soc_min", r.soc_min,
            "0 <= soc_min < soc_max (SoC window not reversed)");
  c.require(r.soc_max <= 1.0, "battery.soc_max", r.soc_max, "soc_min < soc_max <= 1");
  c.range("battery.temperature_c", r.bat_temperature_c, -40.0, 80.0, "degC");
  c.require(r.bat_max_discharge_a > 0.0 && r.bat_max_discharge_a <= 2000.0, "battery.max_discharge_a",
            r.bat_max_discharge_a, "0 < value <= 2000 A");
  c.require(r.bat_max_charge_a > 0.0 && r.bat_max_charge_a <= 2000.0, "battery.max_charge_a", r.bat_max_charge_a,
            "0 < value <= 2000 A (magnitude)");
  double v_max = 0.0, v_min = 0.0;
  fillBattery({data_dir + "/" + r.battery_cell, data_dir + "/" + r.battery_capacity, r.bat_temperature_c,
               r.cells_series, r.cells_parallel},
              p, &v_max, &v_min);
  // 48 V class: the bus stays below 60 V (ISO 21780 / VDA 320 upper limit).
  c.require(v_max <= 60.0, "battery.cells_series", r.cells_series,
            "cells_series x cell max voltage <= 60 V (48 V class); it gives " + std::to_string(v_max) + " V");
  p->bat_max_discharge_a = static_cast<float>(r.bat_max_discharge_a);
  p->bat_max_charge_a = static_cast<float>(r.bat_max_charge_a);
  p->soc_min = static_cast<float>(r.soc_min);
  p->soc_max = static_cast<float>(r.soc_max);
  c.range("electrical.aux_power_w", r.aux_power_w, 0.0, 5000.0, "W");
  p->aux_power_w = static_cast<float>(r.aux_power_w);
}

// The speed-tracking driver, the baseline energy management and the plant's step and accounting.
void loadDriverEmsPlant(const RawConfig& r, const Checker& c, VehicleConfig* cfg) {
  c.range("driver.kp_per_s", r.kp_per_s, 0.01, 20.0, "1/s");
  c.range("driver.ki_per_s2", r.ki_per_s2, 0.0, 20.0, "1/s^2");
  c.range("driver.integral_limit_m", r.integral_limit_m, 0.0, 100.0, "m");
  cfg->driver = {static_cast<float>(r.kp_per_s), static_cast<float>(r.ki_per_s2),
                 static_cast<float>(r.integral_limit_m)};
  c.require(r.soc_target > r.soc_min && r.soc_target < r.soc_max, "ems.soc_target", r.soc_target,
            "battery.soc_min < value < battery.soc_max");
  c.range("ems.cs_gain_w_per_soc", r.cs_gain_w_per_soc, 0.0, 1e6, "W per unit SoC");
  c.range("ems.cs_max_power_w", r.cs_max_power_w, 0.0, 20000.0, "W");
  c.range("ems.assist_load_fraction", r.assist_load_fraction, 0.0, 1.0, "");
  c.require(r.assist_soc_min >= r.soc_min && r.assist_soc_min < r.soc_max, "ems.assist_soc_min", r.assist_soc_min,
            "battery.soc_min <= value < battery.soc_max");
  c.range("ems.start_stop_speed_mps", r.start_stop_speed_mps, 0.0, 10.0, "m/s");
  c.require(r.start_stop_soc_min >= r.soc_min && r.start_stop_soc_min < r.soc_max, "ems.start_stop_soc_min",
            r.start_stop_soc_min, "battery.soc_min <= value < battery.soc_max");
  cfg->ems = {static_cast<float>(r.soc_target),        static_cast<float>(r.cs_gain_w_per_soc),
              static_cast<float>(r.cs_max_power_w),    static_cast<float>(r.assist_load_fraction),
              static_cast<float>(r.assist_soc_min),    static_cast<float>(r.start_stop_speed_mps),
              static_cast<float>(r.start_stop_soc_min)};
  c.range("simulation.step_s", r.step_s, 0.001, 1.0, "s");
  c.range("accounting.soc_correction_efficiency", r.soc_correction_efficiency, 0.05, 1.0, "");
  cfg->plant = {static_cast<float>(r.step_s), static_cast<float>(r.soc_correction_efficiency)};
}

}  // namespace

std::string defaultVehicleIni() { return shippedPath("config", ECO_CONFIG_DIR) + "/vehicle.ini"; }
std::string defaultDataDir() { return shippedPath("data", ECO_DATA_DIR); }

VehicleConfig loadConfig(const std::string& ini_path, const std::string& data_dir) {
  const RawConfig r = readIni(ini_path);
  const Checker c(ini_path);
  VehicleConfig cfg{};
  cfg.ini_path = ini_path;
  model::VehicleParams& p = cfg.vehicle;
  loadBody(r, c, &p);
  loadEngine(r, c, data_dir, &p);
  loadDriveline(r, c, data_dir, &p);
  loadBsg(r, c, data_dir, &p);
  loadBattery(r, c, data_dir, &p);
  loadDriverEmsPlant(r, c, &cfg);
  cfg.thermal = thermalParams(r, c, p, r.map_speed_min_rpm * kRpmToRadps, r.map_speed_max_rpm * kRpmToRadps);
  return cfg;
}

model::VehicleParams loadVehicle(const std::string& ini_path) { return loadConfig(ini_path).vehicle; }

}  // namespace eco::params
