#include "mpc/config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/dp_solver.hpp"
#include "dp/route_dp.hpp"
#include "dp/work_limits.hpp"
#include "params/option_check.hpp"

namespace eco::mpc {

namespace po = boost::program_options;

namespace {

// A number option with its default shown as the user would type it (not 0.80000000000000004).
po::typed_value<double>* number(double* field) {
  return po::value(field)->default_value(*field, params::showNumber(*field));
}

}  // namespace

void DpMpcConfig::addOptions(po::options_description& desc) {
  const PaceCost pace;
  const std::string pace_help =
      "behind a moving leader, with a signal within the horizon or " + params::showNumber(pace.signal_range_m) +
      " m beyond it: the price of each second by which the time gap to the leader would grow over the horizon "
      "(beyond " + params::showNumber(pace.tolerance_s) + " s), in stage-cost units; 0: off "
      "(mpc/leader_constraint.hpp, PaceCost)";
  desc.add_options()("backend", po::value(&backend)->default_value(backend),
                     "DP backend: auto | cuda | cpu-parallel | cpu-serial")(
      "grid", po::value(&grid)->default_value(grid), "DP grid: paper | coarse | NV,NSOC,NT,NTE,NTB")(
      "horizon-steps", po::value(&horizon_steps)->default_value(horizon_steps),
      "N_H: spatial steps per horizon, 1 .. 500")("dd", number(&dd_m), "spatial step [m], 0.5 .. 100")(
      "tf", number(&tf_s), "t_f: the time the horizon may take, and the SPaT window [s], 1 .. 3600")(
      "lookahead-steps", po::value(&lookahead_steps)->default_value(lookahead_steps),
      "experimental: a look-ahead DP over this many spatial steps (e.g. 80) adds a time-dependent part to the "
      "horizon's terminal cost instead of the corridor DP (with --corridor-dp off; docs/CONTROLLER.md)")(
      "lookahead-tf", number(&lookahead_tf_s),
      "the look-ahead DP's time axis [s], up to 7200; the SPaT forecast covers all but its last 60 s")(
      "corridor-dp", po::value(&corridor_dp)->default_value(corridor_dp, corridor_dp ? "on" : "off"),
      "on | off: a time-dependent DP over the whole remaining route prices every signal ahead in the horizon's "
      "terminal cost (dp/corridor_dp.hpp); off: the route DP's alone, as in the paper")(
      "corridor-margin", number(&corridor_margin_s),
      "the corridor DP aims this many seconds inside each green window [s], 0 .. 60")(
      "late-cost", number(&late_cost_per_s),
      "the corridor DP's price of each second of arrival after the trip-time budget, in stage-cost units "
      "(gamma fuel_g + (1 - gamma) s): at gamma 0.8, 10 is 12.5 g/s")(
      "pace-cost", number(&pace_cost_per_s),
      pace_help.c_str())(
      "accel-max", number(&accel_max_mps2), "DP acceleration limit a_max [m/s^2], (0, 2.5]")(
      "gamma",
      po::value<std::string>()
          ->default_value(gamma_auto ? "auto" : params::showNumber(gamma))
          ->notifier([this](const std::string& v) { setGamma(v); }),
      "DP stage cost (gamma fuel + (1 - gamma)) dt: a number 0 .. 1 (lower favours travel time), or auto: "
      "calibrated on the route so that the open road's trip takes its minimum time plus --time-slack "
      "(docs/CONTROLLER.md, \"The time price\")")(
      "time-slack", number(&time_slack),
      "with --gamma auto: the open road's trip time over its minimum, a share 0 .. 1 (0.1: 10 %)")(
      "cache-dir", po::value(&cache_dir),
      "route-DP and time-price cache directory (default $XDG_CACHE_HOME/ecodrive)")(
      "record-mpc", po::value(&record_path), "dp-mpc: write every horizon solve to FILE (for ecodrive mpc-replay)");
}

void DpMpcConfig::validate() const {
  params::requireIntRange("--horizon-steps", horizon_steps, 1, 500, "");
  params::requireRange("--dd", dd_m, 0.5, 100.0, "m");
  params::requireRange("--tf", tf_s, 1.0, 3600.0, "s");
  params::requireIntRange("--lookahead-steps", lookahead_steps, 0, 2000, "(0: off)");
  params::requireRange("--lookahead-tf", lookahead_tf_s, 0.0, 7200.0, "s");
  params::requireRange("--corridor-margin", corridor_margin_s, 0.0, 60.0, "s");
  params::requireRange("--late-cost", late_cost_per_s, 0.0, 1.0e6, "per s");
  params::requireRange("--pace-cost", pace_cost_per_s, 0.0, 1.0e6, "per s");
  params::requireAboveUpTo("--accel-max", accel_max_mps2, 0.0, kProfileAccelMax_mps2, "m/s^2");
  if (!gamma_auto) params::requireRange("--gamma", gamma, 0.0, 1.0, "");
  params::requireRange("--time-slack", time_slack, 0.0, 1.0, "");
  params::requireAboveUpTo("resolve_interval_s", resolve_interval_s, 0.0, 3600.0, "s");
  params::requireAboveUpTo("filter_decel_mps2", filter_decel_mps2, 0.0, 10.0, "m/s^2");
  if (!(std::isfinite(trip_time_budget_s) && trip_time_budget_s >= 0.0)) {
    throw std::invalid_argument("trip_time_budget_s " + params::showNumber(trip_time_budget_s) +
                                ": expected a finite value >= 0 s (0: none)");
  }
  if (!(std::isfinite(arrival_slack) && arrival_slack <= 10.0)) {
    throw std::invalid_argument("arrival_slack " + params::showNumber(arrival_slack) +
                                ": expected a share <= 10 (negative: no arrival target)");
  }
  if (!(std::isfinite(reference_tolerance) && reference_tolerance <= 10.0)) {
    throw std::invalid_argument("reference_tolerance " + params::showNumber(reference_tolerance) +
                                ": expected a share <= 10 (negative: no reference trip)");
  }
  if ((arrival_slack >= 0.0 || trip_time_budget_s > 0.0) && reference_tolerance >= 0.0) {
    throw std::invalid_argument("reference_tolerance " + params::showNumber(reference_tolerance) +
                                ": a trip-time budget or arrival target is given too; expected one of them");
  }
  if (lookahead_steps != 0 && (lookahead_steps < horizon_steps || lookahead_tf_s < tf_s + 60.0)) {
    throw std::invalid_argument(
        "--lookahead-steps / --lookahead-tf: expected 0 (off) or at least --horizon-steps / --tf + 60 s");
  }
  if (corridor_dp && lookahead_steps != 0) {
    throw std::invalid_argument("--corridor-dp on (the default) and --lookahead-steps: give one or the other");
  }
  if (backend != "auto") dp::parseBackend(backend);  // throws with the name; auto probes CUDA when built
  dp::checkHorizonWork(grid, horizon_steps);
}

void DpMpcConfig::setGamma(const std::string& text) {
  gamma_auto = text == "auto";
  if (gamma_auto) return;
  size_t used = 0;
  try {
    gamma = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::invalid_argument("--gamma '" + text + "': expected auto or a number in [0, 1]");
  }
}

dp::DpSettings DpMpcConfig::settings() const {
  dp::DpSettings s;
  s.gamma = static_cast<float>(gamma);
  s.accel_max_mps2 = static_cast<float>(accel_max_mps2);
  s.yellow_decel_mps2 = static_cast<float>(filter_decel_mps2);
  return s;
}

dp::GridOptions DpMpcConfig::gridOptions(const route::Route& route) const {
  dp::GridOptions go;
  go.sizes = dp::parseGridSizes(grid);
  go.n_steps = horizon_steps;
  go.dd_m = static_cast<float>(dd_m);
  go.tf_s = static_cast<float>(tf_s);
  float v_top = 0.0f;
  for (float v : route.v_max_mps) v_top = std::max(v_top, v);
  go.v_max_mps = std::max(go.v_max_mps, std::ceil(v_top));  // mixed reaches 65 mph
  return go;
}

dp::GridSpec horizonGrid(const DpMpcConfig& config, const route::Route& route, const DpMpcContext& context) {
  dp::GridOptions go = config.gridOptions(route);
  if (context.v_max_mps > 0.0f) go.v_max_mps = context.v_max_mps;
  return dp::makeGrid(go, context.vehicle);
}

dp::CorridorOptions corridorOptions(const DpMpcConfig& config, const DpMpcContext& context) {
  dp::CorridorOptions co;
  co.green_end_margin_s = static_cast<float>(config.corridor_margin_s);
  co.soc_nominal = context.soc_start;
  co.soc_correction_efficiency = context.soc_correction_efficiency;
  co.late_cost_per_s = static_cast<float>(config.late_cost_per_s);
  return co;
}

dp::TimePrice resolveGamma(DpMpcConfig* config, const route::Route& route, const DpMpcContext& context) {
  config->validate();
  if (!config->gamma_auto) return {config->gamma, 0.0, 0.0};
  dp::DpSettings settings = config->settings();
  settings.v_min_moving_mps = context.v_min_moving_mps;
  const dp::TimePrice tp =
      dp::loadOrCalibrateTimePrice(route, horizonGrid(*config, route, context), context.vehicle, settings,
                                   corridorOptions(*config, context), config->time_slack, config->cache_dir);
  config->gamma = tp.gamma;
  config->gamma_auto = false;
  return tp;
}

std::unique_ptr<DpMpc> makeDpMpc(const DpMpcConfig& given, const route::Route& route, const DpMpcContext& context) {
  DpMpcConfig config = given;
  resolveGamma(&config, route, context);
  const dp::GridSpec grid = horizonGrid(config, route, context);
  dp::DpSettings settings = config.settings();
  settings.v_min_moving_mps = context.v_min_moving_mps;
  dp::RouteValue terminal =
      dp::loadOrSolveRouteDp(route, grid, context.vehicle, settings, context.soc_start, config.cache_dir);
  LookaheadOptions la;
  la.n_steps = config.lookahead_steps;
  la.tf_s = static_cast<float>(config.lookahead_tf_s);
  la.soc_target = context.soc_start;
  la.soc_correction_efficiency = context.soc_correction_efficiency;
  la.cache_dir = config.cache_dir;
  const dp::CorridorOptions co = corridorOptions(config, context);
  auto mpc = std::make_unique<DpMpc>(route, grid, context.vehicle, settings, std::move(terminal),
                                     dp::parseBackend(config.backend), config.lookahead_steps > 0 ? &la : nullptr,
                                     config.corridor_dp ? &co : nullptr);
  PaceCost pace;
  pace.cost_per_s = config.pace_cost_per_s;
  mpc->setPaceCost(pace);
  return mpc;
}

}  // namespace eco::mpc
