#ifdef ECO_HAS_SUMO
#include "scenario_cli.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "option_check.hpp"
#include "oracle_gap.hpp"

namespace eco::cli {

namespace {

// --engine-temp-c: 'warm' or a temperature in a physical range.
float parseEngineTemp_c(const std::string& v) {
  constexpr double kMinC = -30.0, kMaxC = 120.0;
  if (v == "warm") return plant::PlantState::kWarmEngine;
  std::size_t used = 0;
  double t = 0.0;
  try {
    t = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(t >= kMinC && t <= kMaxC)) {
    throw std::runtime_error("--engine-temp-c " + v + ": expected 'warm' or a temperature in [-30, 120] degC");
  }
  return static_cast<float>(t);
}

}  // namespace

namespace po = boost::program_options;

namespace {

// "+P%" after a form's name: P / 100, 0 <= P <= 1000; false when text is not of that shape.
bool parseSharePercent(const std::string& text, double* share) {
  if (text.size() < 3 || text[0] != '+' || text.back() != '%') return false;
  const std::string pct = text.substr(1, text.size() - 2);
  size_t used = 0;
  try {
    *share = std::stod(pct, &used) / 100.0;
  } catch (const std::exception&) {
    return false;
  }
  return used == pct.size() && *share >= 0.0 && *share <= 10.0;
}

}  // namespace

TripTimeBudget parseTripTimeBudget(const std::string& text) {
  const auto bad = [&]() {
    return std::invalid_argument("--trip-time-budget '" + text +
                                 "': expected auto, none, seconds in (0, 86400], baseline[+P%], free-flow[+P%] "
                                 "or reference[+P%] (0 <= P <= 1000)");
  };
  TripTimeBudget b;
  if (text == "none") return b;
  if (text == "auto") {
    b.automatic = true;
    return b;
  }
  for (const std::string form : {"baseline", "free-flow", "reference"}) {
    if (text.rfind(form, 0) != 0) continue;
    double* share = form == "baseline" ? &b.baseline_share
                    : form == "free-flow" ? &b.free_flow_slack
                                          : &b.reference_tolerance;
    (form == "baseline" ? b.from_baseline : form == "free-flow" ? b.from_free_flow : b.from_reference) = true;
    if (text.size() != form.size() && !parseSharePercent(text.substr(form.size()), share)) throw bad();
    return b;
  }
  size_t used = 0;
  try {
    b.seconds = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  if (used != text.size() || !(b.seconds > 0.0 && b.seconds <= 86400.0)) throw bad();
  return b;
}

static void addControllerOptions(po::options_description& desc, cosim::ScenarioConfig& c, ScenarioText& text);

void addScenarioOptions(po::options_description& desc, cosim::ScenarioConfig& c, ScenarioText& text) {
  desc.add_options()("corridor", po::value(&c.corridor)->default_value("urban"),
                     "urban | mixed | actuated | smoke (built corridors) or PATH.sumocfg (any SUMO network)")(
      "density", po::value(&c.density)->default_value("none"),
      "background traffic: none | light | medium | heavy (the corridor's <name>.<density>.rou.xml)")(
      "seed", po::value(&c.seed)->default_value(42), "SUMO's random seed (demand and drivers)")(
      "out", po::value(&c.out_dir), "write DIR/CONTROLLER/{summary.json,trace.csv} (and SUMO's outputs)")(
      "warmup-s", po::value(&c.warmup_s),
      "background traffic simulated before the ego enters [s] (default: 120 on a built corridor; 0 on a "
      "PATH.sumocfg: the ego departs at the scenario's begin time)")(
      "depart", po::value(&c.depart_s), "the ego's departure, as SUMO's sim time [s] (instead of --warmup-s)")(
      "step-length", po::value(&c.step_length_s)->default_value(0.0, "the configuration's"),
      "SUMO's step length [s] (a --sumo-arg --step-length wins)")(
      "ego-id", po::value(&c.ego_id)->default_value("ego"), "vehicle id of the ego (not one of the scenario's)")(
      "ego-route", po::value(&text.ego_route)->notifier([&text](const std::string&) { text.ego_route_given = true; }),
      "the ego's edges, \"EDGE EDGE ...\" (default: the route 'ego_route')")(
      "ego-from", po::value(&c.ego_from), "with --ego-to: the ego's route as SUMO's router finds it")(
      "ego-to", po::value(&c.ego_to), "see --ego-from")("ego-type", po::value(&c.ego_type),
                                                        "the ego's vType, one of the scenario's or DEFAULT_VEHTYPE "
                                                        "(default: its vType 'ego', else ecodrive's own)")(
      "sumo-port", po::value(&c.sumo_port)->default_value(0),
      "connect through libtraci to a running `sumo -c X.sumocfg --remote-port P` instead of embedding libsumo")(
      "sumo-host", po::value(&c.sumo_host)->default_value("localhost"), "host of --sumo-port")(
      "sumo-binary", po::value(&c.sumo_binary),
      "launch this SUMO server for each run and drive it through libtraci (default: SUMO embedded through libsumo; "
      "a client-only build launches the server found at configure time)")(
      "sumo-timeout", po::value(&c.sumo_timeout_s)->default_value(c.sumo_timeout_s),
      "with --sumo-port: fail when SUMO has not answered a request within this [s], (0, 3600]")(
      "sumo-arg", po::value(&c.sumo_args)->composing(),
      "an argument for SUMO (repeatable: --sumo-arg=--additional-files --sumo-arg=extra.add.xml); an option replaces "
      "ecodrive's of the same name (--step-length, --seed, ...), while --additional-files and --route-files add to "
      "the configuration's own")(
      "sumo-output", po::bool_switch(&c.sumo_output), "also write SUMO's fcd.xml and tripinfo.xml (needs --out)")(
      "strict", po::bool_switch(&c.strict),
      "switch SUMO's safe-speed and red-light checks off for the commanded ego: the controller alone keeps it safe")(
      "lane-choice", po::value(&c.lane_choice.enabled)->default_value(c.lane_choice.enabled, "on"),
      "on | off: dp-mpc and eco-approach ask for the lane beside when the car ahead holds them 2 m/s below the "
      "limit and that lane is faster (cosim/runner/lane_choice.hpp); off: SUMO's lane-change model alone, as "
      "for the baseline");
  addControllerOptions(desc, c, text);
}

// The DP-MPC and eco-approach options, the vehicle file and the run's limits.
static void addControllerOptions(po::options_description& desc, cosim::ScenarioConfig& c, ScenarioText& text) {
  c.mpc.addOptions(desc);
  desc.add_options()(
      "trip-time-budget", po::value(&text.trip_time_budget)->default_value(text.trip_time_budget),
      (std::string("dp-mpc arrives within this after departing, or pays for each second late in the corridor DP "
      "(docs/CONTROLLER.md): auto (reference with --density none, else none) | reference[+P%] (an ordinary "
      "driver's trip through the same signals: no second before its arrival counts, late past it plus P %; "
      "without +P%, " +
          std::to_string(static_cast<int>(std::lround(100.0 * dp::kDefaultReferenceTolerance))) +
          " %) | free-flow[+P%] (the corridor DP's minimum-time trip plus P %; without +P%, " +
          std::to_string(static_cast<int>(std::lround(100.0 * dp::kDefaultArrivalSlack))) +
          " %) | none | SECONDS | baseline[+P%] (compare: the baseline run's travel time plus P %)").c_str()))(
      "eco-range", po::value(&c.eco.range_m)->default_value(c.eco.range_m),
      "eco-approach: the approach starts this far before a signal's stop line [m]")(
      "eco-min-speed", po::value(&c.eco.v_min_mps)->default_value(c.eco.v_min_mps),
      "eco-approach: the slowest cruise it plans to meet a green; below it the car stops [m/s]")(
      "eco-margin", po::value(&c.eco.margin_s)->default_value(c.eco.margin_s),
      "eco-approach: the planned arrival lies this far inside a green window (switch-time margin) [s]")(
      "eco-accel", po::value(&c.eco.accel_mps2)->default_value(c.eco.accel_mps2),
      "eco-approach: the acceleration of its trajectory (speeding up, departing) [m/s^2]")(
      "eco-decel", po::value(&c.eco.decel_mps2)->default_value(c.eco.decel_mps2),
      "eco-approach: the deceleration of its trajectory (slowing to a green, a stop, a lower limit) [m/s^2]")(
      "oracle-signal-log", po::value(&c.oracle_signal_log),
      "oracle: signals.csv of a first run of the same scenario, the actuated signals' timings (needed where the "
      "route has one; compare passes dp-mpc's)")(
      "config", po::value(&c.vehicle_ini), "vehicle parameter file (default config/vehicle.ini)")(
      "engine-temp-c", po::value<std::string>()->default_value("warm")->notifier([&c](const std::string& v) {
        c.engine_temp_c = parseEngineTemp_c(v);
      }),
      "the ego's engine temperature at insertion [degC], or 'warm' (the thermostat's; the default)")(
      "max-drive-s", po::value(&c.max_drive_s)->default_value(3600.0),
      "fail when the ego has not arrived after this [s], (0, 86400]")("quiet", po::bool_switch(&c.quiet), "no progress lines");
}

void addRunOptions(po::options_description& desc, cosim::ScenarioConfig& cfg, ScenarioText& text) {
  desc.add_options()("controller", po::value(&cfg.controller)->default_value("baseline"), "baseline | glosa | eco-approach | dp-mpc | oracle")(
      "spat-record", po::value(&cfg.spat_record),
      "write the SPaT messages the run's forecast produced to FILE (JSON Lines, docs/SPAT_FEED.md)")(
      "spat-feed", po::value(&cfg.spat_feed),
      "read the signals' SPaT from FILE, a feed of recorded messages (docs/SPAT_FEED.md), instead of the live "
      "signal controllers")(
      "spat-feed-max-age", po::value(&cfg.spat_feed_max_age_s)->default_value(cfg.spat_feed_max_age_s),
      "with --spat-feed: a signal whose latest message is older than this [s], (0, 3600], is unknown (no green "
      "planned there)");
  addScenarioOptions(desc, cfg, text);
}

namespace {

// Every number of the scenario options: finite and in the range its --help states (the DP-MPC's: its own check).
void checkNumbers(const cosim::ScenarioConfig& c) {
  if (!std::isnan(c.warmup_s)) requireRange("--warmup-s", c.warmup_s, 0.0, 86400.0, "s");
  requireIntRange("--sumo-port", c.sumo_port, 0, 65535, "(0: embed libsumo)");
  requireAboveUpTo("--sumo-timeout", c.sumo_timeout_s, 0.0, 3600.0, "s");
  requireAboveUpTo("--max-drive-s", c.max_drive_s, 0.0, 86400.0, "s");
  requireAboveUpTo("--spat-feed-max-age", c.spat_feed_max_age_s, 0.0, 3600.0, "s");
  c.mpc.validate();
}

}  // namespace

TripTimeBudget finishScenarioConfig(cosim::ScenarioConfig& c, const ScenarioText& text) {
  std::istringstream is(text.ego_route);
  for (std::string e; is >> e;) c.ego_route.push_back(e);
  if (text.ego_route_given && c.ego_route.empty()) {
    throw std::invalid_argument("--ego-route '" + text.ego_route + "': no edges given (expected \"EDGE EDGE ...\")");
  }
  checkNumbers(c);
  if (!c.ego_route.empty() && (!c.ego_from.empty() || !c.ego_to.empty())) {
    throw std::invalid_argument("--ego-route and --ego-from/--ego-to: give one or the other");
  }
  if (c.density != "none" && c.density != "light" && c.density != "medium" && c.density != "heavy") {
    throw std::invalid_argument("--density " + c.density + ": expected none, light, medium or heavy");
  }
  if (!std::isnan(c.depart_s) && !std::isnan(c.warmup_s)) {
    throw std::invalid_argument("--depart and --warmup-s: give one or the other");
  }
  if (!(c.step_length_s >= 0.0)) {
    throw std::invalid_argument("--step-length " + std::to_string(c.step_length_s) +
                                ": expected > 0 s (0: the configuration's)");
  }
  if (!c.sumo_binary.empty() && c.sumo_port > 0) {
    throw std::invalid_argument("--sumo-binary " + c.sumo_binary + " and --sumo-port: give one or the other");
  }
  if (c.sumo_output && c.out_dir.empty()) throw std::invalid_argument("--sumo-output needs --out DIR");
  if (!c.spat_feed.empty() && c.spat_feed == c.spat_record) {
    throw std::invalid_argument("--spat-feed and --spat-record " + c.spat_feed + ": the same file");
  }
  cosim::checkEcoApproachOptions(c.eco);
  c.glosa_range_m = c.mpc.horizon_steps * c.mpc.dd_m;
  TripTimeBudget budget = parseTripTimeBudget(text.trip_time_budget);
  if (!budget.from_baseline && budget.seconds > 0.0 && !c.mpc.corridor_dp) {
    throw std::invalid_argument("--trip-time-budget needs --corridor-dp on (the corridor DP prices the lateness)");
  }
  // auto: the reference where the corridor DP prices it and no traffic delays the car behind it
  if (budget.automatic) budget.from_reference = c.density == "none" && c.mpc.corridor_dp;
  if (budget.from_reference && !c.mpc.corridor_dp) {
    throw std::invalid_argument("--trip-time-budget " + text.trip_time_budget +
                                " needs --corridor-dp on (the corridor DP prices the reference trip)");
  }
  c.mpc.trip_time_budget_s = budget.seconds;
  if (!budget.from_free_flow) {
    c.mpc.arrival_slack = -1.0;  // a budget of its own, or none
  } else {
    c.mpc.arrival_slack = budget.free_flow_slack >= 0.0 ? budget.free_flow_slack : dp::kDefaultArrivalSlack;
  }
  c.mpc.reference_tolerance = !budget.from_reference           ? -1.0
                              : budget.reference_tolerance >= 0.0 ? budget.reference_tolerance
                                                                 : dp::kDefaultReferenceTolerance;
  return budget;
}

std::string comparisonTable(const std::vector<cosim::RunSummary>& runs) {
  const cosim::RunSummary* base = nullptr;
  for (const auto& r : runs) {
    if (r.controller == "baseline" && r.complete) base = &r;
  }
  const cosim::RunSummary* oracle = oracleRun(runs);
  std::ostringstream o;
  char b[256];
  auto row = [&](const char* label, auto cell) {
    std::snprintf(b, sizeof b, "  %-28s", label);
    o << b;
    for (const auto& r : runs) {
      o << (r.complete ? cell(r) : std::string("            -"));
    }
    o << "\n";
  };
  auto f = [&](const char* fmt, double v) {
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  std::snprintf(b, sizeof b, "  %-28s", "");
  o << b;
  for (const auto& r : runs) {
    std::snprintf(b, sizeof b, "%13s", r.controller.c_str());
    o << b;
  }
  o << "\n";
  row("fuel [g]", [&](const auto& r) { return f("%13.1f", r.fuel_g); });
  row("fuel [L/100 km]", [&](const auto& r) { return f("%13.3f", r.fuel_l_per_100km); });
  row("SoC-corrected fuel [g]", [&](const auto& r) { return f("%13.1f", r.fuel_corrected_g); });
  row("saving vs baseline [%]", [&](const auto& r) {
    return base ? f("%13.1f", 100.0 * (1.0 - r.fuel_corrected_g / base->fuel_corrected_g))
                : std::string("            -");
  });
  if (oracle) {
    row("gap to oracle [%]", [&](const auto& r) { return f("%+13.1f", 100.0 * gapToOracle(r, *oracle)); });
  }
  row("travel time [s]", [&](const auto& r) { return f("%13.1f", r.travel_time_s); });
  row("travel time vs baseline [%]", [&](const auto& r) {
    return base ? f("%+13.1f", 100.0 * (r.travel_time_s / base->travel_time_s - 1.0)) : std::string("            -");
  });
  row("stops", [&](const auto& r) { return f("%13.0f", r.stops); });
  row("SoC start", [&](const auto& r) { return f("%13.4f", r.soc_start); });
  row("SoC end", [&](const auto& r) { return f("%13.4f", r.soc_end); });
  row("red-light violations", [&](const auto& r) { return f("%13.0f", r.red_light_violations); });
  row("yellow entries", [&](const auto& r) { return f("%13.0f", r.yellow_entries); });
  row("collisions", [&](const auto& r) { return f("%13.0f", r.collisions); });
  row("teleports", [&](const auto& r) { return f("%13.0f", r.teleports); });
  row("overrides (SUMO won)", [&](const auto& r) { return f("%13.0f", r.overrides); });
  row("infeasible horizons", [&](const auto& r) { return f("%13.0f", r.infeasible_horizons); });
  row("incomplete plans", [&](const auto& r) { return f("%13.0f", r.incomplete_plans); });
  row("solver ms mean", [&](const auto& r) { return f("%13.2f", r.solver_ms_mean); });
  row("solver ms variance", [&](const auto& r) { return f("%13.2f", r.solver_ms_var); });
  row("solver ms max", [&](const auto& r) { return f("%13.2f", r.solver_ms_max); });
  row("wall time [s]", [&](const auto& r) { return f("%13.1f", r.wall_s); });
  for (const auto& r : runs) {
    if (!r.complete) o << "  " << r.controller << " FAILED: " << r.error << "\n";
  }
  return o.str();
}

}  // namespace eco::cli
#endif  // ECO_HAS_SUMO
