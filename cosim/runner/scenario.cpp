#include "cosim/runner/scenario.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cosim/libsumo_sim.hpp"
#include "cosim/route_geometry.hpp"
#include "cosim/runner/controllers.hpp"
#include "cosim/runner/signal_log.hpp"
#include "cosim/runner/ego_plant.hpp"
#include "cosim/runner/sumo_start.hpp"
#include "cosim/spat_feed.hpp"
#include "cosim/spat_forecast.hpp"
#include "cosim/traci_sim.hpp"
#include "dp/corridor_dp.hpp"
#include "params/install_paths.hpp"
#include "cosim/runner/interrupt.hpp"
#include "dp/work_limits.hpp"
#include "params/input_file.hpp"
#include "params/vehicle_config.hpp"
#include "plant/cycle_runner.hpp"

#ifndef ECO_SUMO_HOME
#define ECO_SUMO_HOME "/usr/share/sumo"
#endif
#ifndef ECO_SUMO_SERVER
#define ECO_SUMO_SERVER "sumo"
#endif
#ifndef ECO_CORRIDORS_DIR
#define ECO_CORRIDORS_DIR "sumo_networks"
#endif

namespace eco::cosim {
namespace {

namespace fs = std::filesystem;

constexpr double kLitresPer100kmPerMpg = 235.2146;  // US gallon and mile
constexpr double kStopBelow_mps = 0.1;              // a stop: below this after having been above kStopArm
constexpr double kStopArm_mps = 1.0;
constexpr double kOverrideTolerance_mps = 0.05;  // SUMO's speed differs from the command by more
constexpr double kInsertTimeout_s = 300.0;       // the ego must find room on its first lane by then
constexpr double kSignalRangeExtra_m = 50.0;     // signals reported beyond the DP horizon
// Route signals this far ahead that SUMO did not report (or placed wrongly) are read from their programs
// (routeSignalsBeyond); a signal this far ahead cannot be the one the safety filter brakes for.
constexpr double kBeyondSumo_m = 1000.0;
constexpr double kWarnEvery_s = 60.0;            // progress line period
constexpr double kCorridorSlowest_mps = 5.0;     // the corridor DP's forecast covers a trip at this mean speed
// A step's forecast, where the corridor DP alone reads the whole span, covers t_f and this more: t_f as the horizon
// DP's float grid holds it (DpMpc::forecastHorizon_s) may round above the option.
constexpr double kStepSpanBeyondTf_s = 1.0;

// A signal (interrupt.hpp) ends the run at the step it is noticed.
void throwIfInterrupted() {
  if (const int sig = interruptSignal()) throw ScenarioError(interruptReason(sig));
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Why SUMO applied another speed than the command (normal mode: its checks win).
std::string overrideCause(const EgoState& s, const LeaderInfo& leader, const std::vector<SignalWindows>& sig,
                          double v_cmd) {
  if (s.speed_mps < v_cmd) {
    if (leader.present && leader.gap_m < 2.0 * s.speed_mps + 15.0) return "leader";
    if (!sig.empty() && sig.front().distance_m < 60.0 && !isGreenState(sig.front().state_now)) return "signal";
    if (s.allowed_speed_mps + 1e-6 < v_cmd) return "speed_limit";
    // SUMO's car-following model approaching the limit on a free road (EIDM's IDM term).
    if (s.speed_mps > 0.8 * s.allowed_speed_mps) return "free_speed";
  }
  return "accel_limits";
}

struct TraceWriter {
  std::ofstream f;
  void open(const fs::path& p) {
    f.open(p);
    if (!f) throw ScenarioError(p.string() + ": cannot write the trace");
    f << "time_s,distance_m,speed_mps,accel_mps2,speed_cmd_mps,v_target_mps,gear,engine_on,engine_speed_rpm,"
         "engine_torque_nm,bsg_torque_nm,fuel_rate_gps,fuel_cum_g,battery_current_a,soc,grade,solver_ms,"
         "leader_gap_m,leader_speed_mps,signal_id,signal_dist_m,signal_state,signal_green_now,lane,override,filter\n";
  }
};

// The span of the SPaT forecast the corridor DP reads: its time axis for a slow trip over the whole route.
double corridorForecast_s(const RouteGeometry& geom) {
  return dp::CorridorOptions{}.span_s + geom.length_m / kCorridorSlowest_mps;
}

// The signals one step sees ahead of the ego, before their forecast.
struct SignalsSeen {
  std::vector<SignalAhead> sumo;    // SUMO's, within the signal range
  std::vector<SignalAhead> beyond;  // the route's at least kBeyondSumo_m ahead that SUMO did not report or placed
                                    // wrongly, read from their programs (routeSignalsBeyond), where read
  double t_s = 0.0, dist_m = 0.0, speed_mps = 0.0;  // the step's time and the ego's route coordinate and speed
};

// The SPaT forecast over options' span of the signals `ahead` of the ego, each matched to its route signal.
std::vector<SignalWindows> routeForecast(const std::vector<SignalAhead>& ahead, const SignalsSeen& at,
                                         const RouteGeometry& geom, SpatSource& spat, const SpatOptions& options) {
  std::vector<SignalWindows> out = spat.forecast(ahead, at.t_s, at.speed_mps, options);
  for (auto& w : out) w.route_signal_id = geom.matchSignal(w.tls_id, at.dist_m + w.distance_m);
  return out;
}

// Adds the forecast of the signals beyond SUMO's reach to `signals` (SUMO's, matched to the route) and keeps
// the list nearest first.
void addSignalsBeyondSumo(const SignalsSeen& seen, const RouteGeometry& geom, SpatSource& spat,
                          const SpatOptions& options, std::vector<SignalWindows>* signals) {
  for (auto& w : routeForecast(seen.beyond, seen, geom, spat, options)) signals->push_back(std::move(w));
  std::stable_sort(signals->begin(), signals->end(),
                   [](const SignalWindows& a, const SignalWindows& b) { return a.distance_m < b.distance_m; });
}

// The route signal ids of `signals`.
std::vector<int> routeSignalIds(const std::vector<SignalWindows>& signals) {
  std::vector<int> ids;
  for (const auto& w : signals) ids.push_back(w.route_signal_id);
  return ids;
}

// The ego's route, checked against the network before anything runs: --ego-route, else --ego-from/--ego-to
// (SUMO's router), else the scenario's route 'ego_route'.
std::vector<std::string> egoRoute(TrafficSim& sim, const ScenarioConfig& c, const std::string& ego_type) {
  std::vector<std::string> edges = c.ego_route;
  if (edges.empty() && (!c.ego_from.empty() || !c.ego_to.empty())) {
    if (c.ego_from.empty() || c.ego_to.empty()) throw ScenarioError("--ego-from and --ego-to go together");
    for (const auto& e : {c.ego_from, c.ego_to}) {
      if (!sim.hasEdge(e)) throw ScenarioError("--ego-from/--ego-to: edge '" + e + "' is not in the network");
    }
    edges = sim.findRoute(c.ego_from, c.ego_to, ego_type);
    if (edges.empty())
      throw ScenarioError("--ego-from " + c.ego_from + " --ego-to " + c.ego_to + ": SUMO finds no route");
  }
  if (edges.empty()) {
    try {
      edges = sim.routeEdges("ego_route");
    } catch (const SimError&) {
      throw ScenarioError(
          "the network has no route 'ego_route': give --ego-route \"EDGE EDGE ...\" or --ego-from/--ego-to");
    }
  }
  return edges;
}

}  // namespace

bool commandsSpeed(const std::string& controller) {
  return controller == "dp-mpc" || controller == "oracle" || controller == "eco-approach";
}

namespace {

std::unique_ptr<EgoController> makeController(const ScenarioConfig& c, const RouteGeometry& geom,
                                              const params::VehicleConfig& vcfg, float soc0, RunSummary* sum) {
  if (c.controller == "baseline") return makeBaselineController();
  if (c.controller == "glosa") return makeGlosaController();
  if (c.controller == "eco-approach") return makeEcoApproachController(geom, c.eco);
  sum->backend = c.mpc.backend;
  sum->trip_time_budget_s = c.mpc.trip_time_budget_s;
  sum->late_cost_per_s = c.mpc.late_cost_per_s;
  mpc::DpMpcConfig m = c.mpc;
  const bool calibrated = m.gamma_auto;
  const dp::TimePrice tp = resolveDpMpcGamma(geom, vcfg, soc0, &m);
  sum->gamma = m.gamma;
  if (calibrated) {
    std::fprintf(stderr,
                 "ecodrive: gamma %.4f (--gamma auto): the open road's trip %.1f s, its minimum %.1f s + %.0f %%\n",
                 m.gamma, tp.t_open_s, tp.t_min_s, 100.0 * m.time_slack);
  }
  if (c.controller == "oracle") {
    const OracleOptions oracle{c.oracle_signal_log};
    return makeDpMpcController(geom, vcfg, m, soc0, corridorForecast_s(geom), &oracle);
  }
  return makeDpMpcController(geom, vcfg, m, soc0, corridorForecast_s(geom));
}

// Warms the background traffic up until depart_s, inserts the ego and steps until it is in the network.
// The warm-up already teaches the SPaT history how long the signals' phases last (history null: none kept).
// Returns the ego's departure time.
double warmUpAndInsert(TrafficSim& sim, const EgoSpec& ego, double depart_s, SpatHistory* history, bool quiet) {
  const std::vector<std::string> tls_ids = history ? sim.signalIds() : std::vector<std::string>{};
  const auto t0 = std::chrono::steady_clock::now();
  double next_note_s = kWarnEvery_s;
  while (sim.time_s() < depart_s - 1e-9) {
    throwIfInterrupted();
    sim.step();
    for (const auto& id : tls_ids) history->observe(sim.signalProgram(id), sim.time_s());
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet && el >= next_note_s) {  // a long warm-up says how far it is
      std::fprintf(stderr, "  warm-up: t=%.0f s of %.0f s (%.0f s wall)\n", sim.time_s(), depart_s, el);
      next_note_s += kWarnEvery_s;
    }
  }
  sim.insertEgo(ego);
  const double t_insert = sim.time_s();
  while (!sim.egoInNetwork()) {
    throwIfInterrupted();
    sim.step();
    if (sim.time_s() - t_insert > kInsertTimeout_s) {
      throw ScenarioError("the ego could not enter its first edge '" + ego.edges.front() + "' within " +
                          std::to_string(static_cast<int>(kInsertTimeout_s)) + " s (lane blocked?)");
    }
  }
  return sim.time_s();
}

// What the drive loop adds up besides the summary's counters.
struct DriveTotals {
  double fuel_g = 0.0;
  double solve_sum_ms = 0.0, solve_sq_ms2 = 0.0;
  double dist0_m = 0.0;
  double t_depart_s = 0.0;
};

// Runs f, adding its wall time to *acc_s.
template <class F>
void timed(double* acc_s, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  *acc_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void countSolve(const ControlOutput& co, RunSummary* sum, DriveTotals* t) {
  if (co.corridor_solved) {
    ++sum->corridor_solves;
    sum->wall_corridor_dp_s += co.corridor_ms / 1000.0;
    sum->arrival_deadline_s = co.arrival_deadline_s;
    sum->reference_arrival_s = co.reference_arrival_s;
  }
  if (co.solved) {
    sum->wall_solves_s += co.solve_ms / 1000.0;
    ++sum->solves;
    t->solve_sum_ms += co.solve_ms;
    t->solve_sq_ms2 += co.solve_ms * co.solve_ms;
    sum->solver_ms_max = std::max(sum->solver_ms_max, co.solve_ms);
    if (co.infeasible) {
      ++sum->infeasible_horizons;
      ++sum->infeasible_causes[co.infeasible_cause];
    }
    if (co.plan_incomplete) ++sum->incomplete_plans;
    if (co.leader_constrained) ++sum->leader_horizons;
    if (co.leader_relaxed) ++sum->leader_relaxed;
  }
  if (!co.filter.empty()) ++sum->filter_steps;
}

// Collisions, teleports, red-light crossings and yellow entries of the last step.
void countEvents(const StepEvents& ev, const std::string& ego_id, RunSummary* sum) {
  for (const auto& col : ev.collisions) {
    ++sum->collisions_all;
    if (col.collider == ego_id || col.victim == ego_id) {
      ++sum->collisions;
      std::fprintf(stderr, "ecodrive at t=%.1f s: collision of ego: %s -> %s (%s) on %s\n", col.time_s,
                   col.collider.c_str(), col.victim.c_str(), col.type.c_str(), col.lane_id.c_str());
    }
  }
  for (const auto& id : ev.teleported_ids) {
    ++sum->teleports_all;
    if (id == ego_id) ++sum->teleports;
  }
  for (const auto& r : ev.ego_red_light) {
    ++sum->red_light_violations;
    std::fprintf(stderr, "ecodrive at t=%.1f s: ego crossed signal %s (link %d) in '%c' at %.1f m/s\n", r.time_s,
                 r.tls_id.c_str(), r.link_index, r.state, r.speed_mps);
  }
  sum->yellow_entries += static_cast<int>(ev.ego_yellow.size());
}

void writeTraceRow(TraceWriter& trace, double t_s, double dist_m, const EgoState& s, double accel_mps2,
                   const ControlInput& in, const ControlOutput& co, const plant::PlantStepOutput& po, double fuel_g,
                   const std::string& override_cause) {
  if (!trace.f.is_open()) return;
  char line[1024];
  const SignalWindows* w = in.signals.empty() ? nullptr : &in.signals.front();
  std::snprintf(line, sizeof line,
                "%.2f,%.3f,%.4f,%.4f,%.4f,%.3f,%d,%d,%.1f,%.3f,%.3f,%.5f,%.4f,%.3f,%.6f,%.5f,%.3f,%s,%s,%s,%s,%c,"
                "%d,%s,%s,%s\n",
                t_s, dist_m, s.speed_mps, accel_mps2, co.speed_cmd_mps, co.v_target_mps, po.gear + 1,
                po.engine_on ? 1 : 0, po.engine_speed_radps * 60.0 / (2.0 * 3.14159265358979), po.engine_torque_nm,
                po.bsg_torque_nm, po.fuel_rate_gps, fuel_g, po.battery_current_a, po.soc, s.grade,
                co.solved ? co.solve_ms : 0.0, in.leader.present ? num(in.leader.gap_m).c_str() : "",
                in.leader.present ? num(in.leader.speed_mps).c_str() : "", w ? w->tls_id.c_str() : "",
                w ? num(w->distance_m).c_str() : "", w ? w->state_now : '-', w ? (isGreenAt(*w, in.t_s) ? 1 : 0) : 0,
                s.lane_id.c_str(), override_cause.c_str(), co.filter.c_str());
  trace.f << line;
  if (!trace.f) throw ScenarioError("trace.csv: write failed (disk full?)");
}

// The parts of one run the drive loop reads and writes.
struct RunParts {
  const ScenarioConfig& c;
  TrafficSim& sim;
  const RouteGeometry& geom;
  EgoController& ctl;
  EgoPlant& plant;
  SignalLog& signal_log;
  TraceWriter& trace;
  RunSummary& sum;
  const std::string& ego_id;
  const SpatFeed* spat_feed;    // --spat-feed, read; null: the live controllers
  SpatFeedWriter* spat_record;  // --spat-record; null: none
};

// The spans of a drive's SPaT forecast and the range of signals read, for the controller of this run.
struct DriveSpans {
  SpatOptions full;  // the run's whole span: the corridor DP's where the controller has one, else the horizon's
  SpatOptions step;  // every step's: full, or the horizon DP's where the controller asks for full (lazy)
  bool lazy = false;         // full is forecast only at the steps that read it (ControlInput::full_span)
  bool beyond_sumo = false;  // the route's signals beyond SUMO's reach are read too (for the corridor DP)
  double signal_range_m = 0.0;
};

DriveSpans driveSpans(const ScenarioConfig& c, const RouteGeometry& geom, bool spat_recorded) {
  const bool commands = commandsSpeed(c.controller);
  const mpc::DpMpcConfig& m = c.mpc;
  const bool lookahead = commands && m.lookahead_steps > 0;
  const bool corridor_dp = commands && m.corridor_dp;
  DriveSpans d;
  d.beyond_sumo = corridor_dp;
  d.signal_range_m =
      corridor_dp ? 1e9 : std::max(m.horizon_steps, lookahead ? m.lookahead_steps : 0) * m.dd_m + kSignalRangeExtra_m;
  d.full.horizon_s = lookahead ? std::max(m.tf_s, m.lookahead_tf_s - mpc::Lookahead::kOpenTail_s) : m.tf_s;
  if (corridor_dp) d.full.horizon_s = corridorForecast_s(geom);
  d.full.comfortable_decel_mps2 = 3.0;
  d.full.yellow_entry_decel_mps2 = kYellowEntryDecel_mps2;
  d.step = d.full;
  // dp-mpc and the oracle read the whole span only where their corridor (or trip) DP solves; eco-approach reads
  // its windows at every step, and a recorded feed holds the whole span of every step for a replay's corridor DP.
  d.lazy = corridor_dp && c.controller != "eco-approach" && !spat_recorded;
  if (d.lazy) d.step.horizon_s = m.tf_s + kStepSpanBeyondTf_s;
  return d;
}

// The SPaT source of a drive: the live controllers or the --spat-feed, written to --spat-record.
class DriveSpat {
 public:
  DriveSpat(const RunParts& r, SpatHistory history) : live_(std::move(history)) {
    source_ = &live_;
    if (r.spat_feed) source_ = &recorded_.emplace(*r.spat_feed, r.c.spat_feed, r.c.spat_feed_max_age_s);
    if (r.spat_record) source_ = &recorder_.emplace(*source_, *r.spat_record);
  }
  SpatSource& source() { return *source_; }

 private:
  LiveSpat live_;
  std::optional<RecordedSpat> recorded_;
  std::optional<SpatRecorder> recorder_;
  SpatSource* source_;
};

// The forecast over the run's whole span of the signals a step saw, made at the step's first request
// (ControlInput::full_span) from the same source: the windows that the step's shorter forecast gave, and
// those beyond it. Its time is the forecast's part of the summary's wall_split.
class FullSpanForecast {
 public:
  FullSpanForecast(const RouteGeometry& geom, SpatSource& spat, const DriveSpans& spans, double* forecast_s)
      : geom_(geom), spat_(spat), spans_(spans), forecast_s_(forecast_s) {}
  void reset(SignalsSeen seen) {
    seen_ = std::move(seen);
    made_ = false;
  }
  const std::vector<SignalWindows>& signals() {
    if (made_) return signals_;
    timed(forecast_s_, [&] {
      signals_ = routeForecast(seen_.sumo, seen_, geom_, spat_, spans_.full);
      if (spans_.beyond_sumo) addSignalsBeyondSumo(seen_, geom_, spat_, spans_.full, &signals_);
    });
    made_ = true;
    return signals_;
  }

 private:
  const RouteGeometry& geom_;
  SpatSource& spat_;
  const DriveSpans& spans_;
  double* forecast_s_;
  SignalsSeen seen_;
  bool made_ = false;
  std::vector<SignalWindows> signals_;
};

// The controller's input at this step: the ego, its leader, and the signals ahead with their forecast over the
// step's span (the route's signals beyond SUMO's reach too where the corridor DP reads them); full: the
// whole span's forecast, made on request, or null where the step's span is the whole one.
ControlInput measure(RunParts& r, const EgoState& s, double dist_m, const DriveSpans& spans, SpatSource& spat,
                     FullSpanForecast* full) {
  TrafficSim& sim = r.sim;
  ControlInput in;
  in.t_s = sim.time_s();
  in.dt_s = sim.stepLength_s();
  in.distance_m = dist_m;
  in.ego = s;
  SignalsSeen seen;
  seen.t_s = in.t_s;
  seen.dist_m = dist_m;
  seen.speed_mps = s.speed_mps;
  timed(&r.sum.wall_sumo_s, [&] {
    in.leader = sim.leader(r.c.leader_range_m);
    seen.sumo = sim.signalsAhead(spans.signal_range_m);
  });
  timed(&r.sum.wall_forecast_s, [&] {
    in.signals = routeForecast(seen.sumo, seen, r.geom, spat, spans.step);
    r.signal_log.observe(in.t_s, in.dt_s, in.signals, r.geom);  // what SUMO reported: the plots' "in range"
    if (!spans.beyond_sumo) return;
    seen.beyond = routeSignalsBeyond(sim, r.geom, dist_m, routeSignalIds(in.signals), kBeyondSumo_m);
    addSignalsBeyondSumo(seen, r.geom, spat, spans.step, &in.signals);
  });
  if (full) {
    in.signals_until_s = in.t_s + spans.step.horizon_s;  // the end of the step's windows (greenWindows)
    full->reset(std::move(seen));
    in.full_span = [full]() -> const std::vector<SignalWindows>& { return full->signals(); };
  }
  in.soc = r.plant.soc();
  return in;
}

// The controller's step; its time is the controller's part of wall_split, less the whole span's forecast that
// the controller asked for.
ControlOutput control(RunParts& r, const ControlInput& in, DriveTotals* t) {
  const double forecast_before_s = r.sum.wall_forecast_s;
  ControlOutput co;
  timed(&r.sum.wall_controller_s, [&] { co = r.ctl.step(in); });
  r.sum.wall_controller_s -= r.sum.wall_forecast_s - forecast_before_s;
  countSolve(co, &r.sum, t);
  return co;
}

// From the ego's departure to its arrival: measure, control, command, step, score, count, trace.
DriveTotals drive(RunParts& r, double t_depart_s, SpatHistory history) {
  const ScenarioConfig& c = r.c;
  TrafficSim& sim = r.sim;
  RunSummary& sum = r.sum;
  const bool commands = commandsSpeed(c.controller);
  const double dt = sim.stepLength_s();
  const DriveSpans spans = driveSpans(c, r.geom, r.spat_record != nullptr);
  DriveSpat drive_spat(r, std::move(history));
  SpatSource& spat = drive_spat.source();
  FullSpanForecast full(r.geom, spat, spans, &sum.wall_forecast_s);
  EgoState s = sim.egoState();
  double dist = r.geom.distanceOf(s.route_index, s.lane_id, s.lane_pos_m);
  DriveTotals t;
  t.dist0_m = dist;
  t.t_depart_s = t_depart_s;
  bool armed = false;
  double next_note = t_depart_s + kWarnEvery_s;
  LaneChoice lanes(c.lane_choice);
  while (true) {
    throwIfInterrupted();
    const ControlInput in = measure(r, s, dist, spans, spat, spans.lazy ? &full : nullptr);
    const ControlOutput co = control(r, in, &t);
    const double v_prev = s.speed_mps;
    timed(&sum.wall_sumo_s, [&] {
      if (commands) {
        sim.setEgoSpeed(co.speed_cmd_mps);
        if (chooseLane(sim, r.geom, dist, s, in.leader, &lanes) != 0) ++sum.lane_requests;
      }
      sim.step();
      if (sim.egoInNetwork()) s = sim.egoState();
    });
    countEvents(sim.lastEvents(), r.ego_id, &sum);
    if (!sim.egoInNetwork()) break;
    dist = r.geom.distanceOf(s.route_index, s.lane_id, s.lane_pos_m);
    const double accel = (s.speed_mps - v_prev) / dt;
    const float grade_rad = static_cast<float>(std::atan(s.grade));
    const plant::PlantStepOutput po = r.plant.step(static_cast<float>(v_prev), static_cast<float>(accel), grade_rad,
                                                   static_cast<float>(dt), co.split);
    t.fuel_g += po.fuel_g;
    if (!po.demand_met) sum.time_demand_not_met_s += dt;
    sum.soc_min = std::min<double>(sum.soc_min, po.soc);
    sum.soc_max = std::max<double>(sum.soc_max, po.soc);
    std::string override_cause;
    if (commands && co.speed_cmd_mps >= 0.0 && std::fabs(s.speed_mps - co.speed_cmd_mps) > kOverrideTolerance_mps) {
      override_cause = overrideCause(s, in.leader, in.signals, co.speed_cmd_mps);
      ++sum.overrides;
      ++sum.override_causes[override_cause];
    }
    if (s.speed_mps > kStopArm_mps) armed = true;
    if (armed && s.speed_mps < kStopBelow_mps) {
      ++sum.stops;
      armed = false;
    }
    writeTraceRow(r.trace, sim.time_s(), dist, s, accel, in, co, po, t.fuel_g, override_cause);
    if (!c.quiet && sim.time_s() >= next_note) {
      std::fprintf(stderr, "  %s: t=%.0f s, %.2f km, %.1f m/s, fuel %.1f g, SoC %.3f\n", c.controller.c_str(),
                   sim.time_s(), (dist - t.dist0_m) / 1000.0, s.speed_mps, t.fuel_g, po.soc);
      next_note += kWarnEvery_s;
    }
    if (sim.time_s() - t_depart_s > c.max_drive_s) {
      throw ScenarioError("the ego did not arrive within " + std::to_string(static_cast<int>(c.max_drive_s)) +
                          " s of driving (at " + std::to_string(static_cast<int>(dist)) + " m of " +
                          std::to_string(static_cast<int>(r.geom.length_m)) + " m)");
    }
  }
  if (!sim.egoArrived()) throw ScenarioError("the ego left the network without arriving");
  return t;
}

// The summary's totals of a completed drive.
void finishSummary(const params::VehicleConfig& vcfg, const EgoPlant& plant, const DriveTotals& t,
                   const RouteGeometry& geom, double t_end_s, RunSummary* sum) {
  const auto& vp = vcfg.vehicle;
  sum->complete = true;
  sum->travel_time_s = t_end_s - t.t_depart_s;
  sum->distance_m = geom.length_m - t.dist0_m;
  sum->fuel_g = t.fuel_g;
  sum->soc_end = plant.soc();
  const double km = sum->distance_m / 1000.0;
  const double de_j = plant::batteryEnergyBetween_j(vp, sum->soc_start, sum->soc_end);
  sum->fuel_corrected_g = t.fuel_g - de_j / (vp.fuel_lhv_j_per_g * vcfg.plant.soc_correction_efficiency);
  sum->fuel_l_per_100km = km > 0.0 ? t.fuel_g / vp.fuel_density_g_per_l / km * 100.0 : 0.0;
  sum->fuel_corrected_l_per_100km = km > 0.0 ? sum->fuel_corrected_g / vp.fuel_density_g_per_l / km * 100.0 : 0.0;
  sum->mpg = sum->fuel_l_per_100km > 0.0 ? kLitresPer100kmPerMpg / sum->fuel_l_per_100km : 0.0;
  sum->soc_in_window = sum->soc_min >= vp.soc_min - 1e-6 && sum->soc_max <= vp.soc_max + 1e-6;
  if (sum->solves > 0) {
    sum->solver_ms_mean = t.solve_sum_ms / sum->solves;
    sum->solver_ms_var = std::max(0.0, t.solve_sq_ms2 / sum->solves - sum->solver_ms_mean * sum->solver_ms_mean);
  }
  sum->engine_correction_max_nm = plant.maxEngineCorrection_nm();
  sum->balance = plant.balance();
  sum->model_gap = plant.modelGap().value_or(plant::ModelGap{});
  sum->sim_end_s = t_end_s;
}

}  // namespace

std::string defaultCorridorsDir() { return params::shippedPath("sumo_networks", ECO_CORRIDORS_DIR); }

std::string resolveSumocfg(const ScenarioConfig& c) {
  const std::string& name = c.corridor;
  if (name.empty()) throw ScenarioError("--corridor: empty (give a corridor name or a PATH.sumocfg)");
  fs::path p;
  if (name.size() > 8 && name.substr(name.size() - 8) == ".sumocfg") {
    p = name;
  } else {
    const std::string dir = c.corridors_dir.empty() ? defaultCorridorsDir() : c.corridors_dir;
    p = fs::path(dir) / name / (name + ".sumocfg");
  }
  const char* expected = "(a built corridor name: urban, mixed, actuated, smoke; or a path to a .sumocfg)";
  if (fs::is_directory(name) || fs::is_directory(p)) {
    throw ScenarioError("--corridor " + name + ": is a directory, expected a .sumocfg file " + expected);
  }
  if (!fs::exists(p)) throw ScenarioError("--corridor " + name + ": " + p.string() + " does not exist " + expected);
  try {
    params::requireInputFile(p.string(), "a SUMO configuration (.sumocfg)");
  } catch (const std::runtime_error& e) {
    throw ScenarioError("--corridor " + name + ": " + e.what());
  }
  return fs::absolute(p).string();
}

std::string summaryJson(const RunSummary& s) {
  using nlohmann::ordered_json;
  ordered_json j = {
      {"controller", s.controller}, {"complete", s.complete}, {"error", s.error},
      {"reason", s.complete ? "" : s.error}, {"corridor", s.corridor}, {"sumocfg", s.sumocfg},
      {"ego_type", s.ego_type}, {"step_length_s", s.step_length_s}, {"depart_s", s.depart_s},
      {"density", s.density}, {"seed", s.seed}, {"strict", s.strict}, {"backend", s.backend},
      // the trip
      {"distance_m", s.distance_m}, {"fuel_g", s.fuel_g}, {"fuel_l_per_100km", s.fuel_l_per_100km}, {"mpg", s.mpg},
      {"fuel_corrected_g", s.fuel_corrected_g}, {"fuel_corrected_l_per_100km", s.fuel_corrected_l_per_100km},
      {"travel_time_s", s.travel_time_s}, {"trip_time_budget_s", s.trip_time_budget_s},
      {"late_cost_per_s", s.late_cost_per_s}, {"arrival_deadline_s", s.arrival_deadline_s},
      {"reference_arrival_s", s.reference_arrival_s}, {"gamma", s.gamma}, {"stops", s.stops}, {"soc_start", s.soc_start},
      {"soc_end", s.soc_end}, {"soc_min", s.soc_min}, {"soc_max", s.soc_max}, {"soc_in_window", s.soc_in_window},
      // safety and what the controller and SUMO did
      {"red_light_violations", s.red_light_violations}, {"yellow_entries", s.yellow_entries},
      {"collisions", s.collisions}, {"teleports", s.teleports}, {"collisions_all", s.collisions_all},
      {"teleports_all", s.teleports_all}, {"overrides", s.overrides}, {"override_causes", s.override_causes},
      {"filter_steps", s.filter_steps}, {"infeasible_horizons", s.infeasible_horizons},
      {"infeasible_causes", s.infeasible_causes}, {"incomplete_plans", s.incomplete_plans},
      {"leader_horizons", s.leader_horizons}, {"lane_requests", s.lane_requests},
      {"leader_relaxed", s.leader_relaxed}, {"solves", s.solves},
      {"solver_ms_mean", s.solver_ms_mean}, {"solver_ms_var", s.solver_ms_var}, {"solver_ms_max", s.solver_ms_max},
      {"engine_correction_max_nm", s.engine_correction_max_nm}, {"time_demand_not_met_s", s.time_demand_not_met_s}};
  ordered_json& balance = j["energy_balance"] = ordered_json::object();
  for (const plant::BalanceRow& r : plant::balanceRows(s.balance)) balance[r.key] = r.value_j;
  ordered_json& gap = j["model_gap"] = ordered_json::object();
  for (const plant::ModelGapRow& r : plant::modelGapRows(s.model_gap)) gap[r.key] = r.value;
  j["sim_end_s"] = s.sim_end_s;
  j["wall_s"] = s.wall_s;
  j["wall_split"] = {
      {"setup_s", s.wall_s - s.wall_drive_s},
      {"drive_s", s.wall_drive_s},
      {"sumo_s", s.wall_sumo_s},
      {"forecast_s", s.wall_forecast_s},
      {"controller_s", s.wall_controller_s},
      {"horizon_solves_s", s.wall_solves_s},
      {"corridor_dp_s", s.wall_corridor_dp_s},
      {"corridor_dp_solves", s.corridor_solves},
      {"drive_other_s", s.wall_drive_s - s.wall_sumo_s - s.wall_forecast_s - s.wall_controller_s}};
  j["real_time_factor"] = s.real_time_factor;
  // A non-finite number is written null; bytes that are not UTF-8 (a message quoting a file) become U+FFFD.
  return j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

namespace {

// summary.json written by rename, so that a reader never sees half of one.
void writeSummary(const fs::path& out, const RunSummary& sum) {
  if (out.empty()) return;
  const fs::path tmp = out / ".summary.json.partial";
  std::ofstream f(tmp);
  f << summaryJson(sum);
  f.close();
  if (!f) throw ScenarioError((out / "summary.json").string() + ": write failed");
  fs::rename(tmp, out / "summary.json");
}

// What a run holds while it runs, and what a failed run still writes.
struct RunState {
  std::unique_ptr<TrafficSim> sim;
  TraceWriter trace;
  SignalLog signal_log;
  RouteGeometry geom;
  bool geom_ready = false;
  RunSummary sum;
  std::optional<SpatFeed> spat_feed;
  std::unique_ptr<SpatFeedWriter> spat_record;
};

// --spat-feed read whole and --spat-record opened, before SUMO starts.
void openSpatFiles(const ScenarioConfig& c, RunState& st) {
  try {
    if (!c.spat_feed.empty()) st.spat_feed = readSpatFeed(c.spat_feed);
  } catch (const std::exception& e) {
    throw ScenarioError(std::string("--spat-feed ") + c.spat_feed + ": " + e.what());
  }
  try {
    if (!c.spat_record.empty()) st.spat_record = std::make_unique<SpatFeedWriter>(c.spat_record);
  } catch (const std::exception& e) {
    throw ScenarioError(std::string("--spat-record ") + c.spat_record + ": " + e.what());
  }
}

// Every check of the input (controller, vehicle file, SUMO options, the ego's id, vType and route), then
// the warm-up, the ego's insertion and its drive to arrival.
void runBody(const ScenarioConfig& c, const fs::path& out, RunState& st) {
  RunSummary& sum = st.sum;
  const params::VehicleConfig vcfg =
      params::loadConfig(c.vehicle_ini.empty() ? params::defaultVehicleIni() : c.vehicle_ini);
  const float soc0 = vcfg.ems.soc_target;
  openSpatFiles(c, st);
  SumoStart start = prepareSumoStart(c, out);
  sum.sumocfg = start.sumocfg;
  sum.ego_type = start.ego_type;
  if (c.sumo_port > 0) {
    st.sim = makeTraciSim();
  } else if (c.sumo_binary.empty() && libsumoBuiltIn()) {
    st.sim = makeLibsumoSim();
  } else {  // a server launched over libtraci: --sumo-binary, or the build has no libsumo
    start.spec.sumo_binary = c.sumo_binary.empty() ? std::string(ECO_SUMO_SERVER) : c.sumo_binary;
    st.sim = makeTraciSim();
  }
  TrafficSim& sim = *st.sim;
  start.spec.read_timeout_s = c.sumo_timeout_s;
  sim.start(start.spec);
  sum.step_length_s = sim.stepLength_s();
  const std::vector<std::string> edges = egoRoute(sim, c, start.ego_type);
  try {
    st.geom = buildRouteGeometry(sim, edges, 10.0);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("--ego-route: ") + e.what());
  }
  st.geom_ready = true;
  const bool dp_controller = c.controller == "dp-mpc" || c.controller == "oracle";
  if (dp_controller) dp::checkRouteWork(st.geom.length_m, c.mpc.dd_m, c.mpc.grid);  // before the route DP allocates
  std::unique_ptr<EgoController> ctl = makeController(c, st.geom, vcfg, soc0, &sum);
  sum.depart_s = egoDepartTime_s(c, start.built_corridor, sim.time_s());
  if (!c.quiet) {
    std::fprintf(stderr, "ecodrive: SUMO step %g s (%s); %s; the ego '%s' departs at t=%g s (begin %g s%s)\n",
                 sum.step_length_s, start.step_length_from.c_str(), start.ego_note.c_str(), c.ego_id.c_str(),
                 sum.depart_s, sim.time_s(), std::isnan(c.depart_s) ? " + warm-up" : ", --depart");
  }
  EgoSpec ego;
  ego.id = c.ego_id;
  ego.type_id = start.ego_type;
  ego.edges = edges;
  SpatHistory spat_history;
  const double t_depart = warmUpAndInsert(sim, ego, sum.depart_s, dp_controller ? &spat_history : nullptr, c.quiet);
  if (commandsSpeed(c.controller)) sim.setEgoSpeedMode(c.strict ? kSpeedModeStrict : kSpeedModeDefault);
  if (!out.empty()) st.trace.open(out / "trace.csv");
  EgoPlant plant(vcfg, soc0, c.engine_temp_c);
  plant.meterModelGap(static_cast<float>(c.mpc.dd_m));
  sum.soc_start = sum.soc_min = sum.soc_max = soc0;
  const SpatFeed* feed = st.spat_feed ? &*st.spat_feed : nullptr;
  RunParts parts{c, sim, st.geom, *ctl, plant, st.signal_log, st.trace, sum, ego.id, feed, st.spat_record.get()};
  DriveTotals totals;
  timed(&sum.wall_drive_s, [&] { totals = drive(parts, t_depart, std::move(spat_history)); });
  // Measured runs have up to ~4 % infeasible horizons; past half, SUMO's driver drove, not the DP.
  if (commandsSpeed(c.controller) && 2 * sum.infeasible_horizons > sum.solves) {
    throw ScenarioError(std::to_string(sum.infeasible_horizons) + " of " + std::to_string(sum.solves) +
                        " horizons infeasible: SUMO's driver drove most of the way; the DP options admit no plan "
                        "(--tf, --dd, --horizon-steps, --grid, --accel-max)");
  }
  ctl->finish();  // its record complete and closed, or an error
  if (st.trace.f.is_open()) {
    st.trace.f.close();
    if (!st.trace.f) throw ScenarioError((out / "trace.csv").string() + ": write failed (disk full?)");
  }
  if (!out.empty()) st.signal_log.write(out, st.geom);  // before the summary can say complete
  if (st.spat_record) {
    try {
      st.spat_record->close();
    } catch (const std::exception& e) {
      throw ScenarioError(std::string("--spat-record: ") + e.what());
    }
  }
  finishSummary(vcfg, plant, totals, st.geom, sim.time_s(), &sum);
  sim.close();
}

}  // namespace

namespace {

// What the oracle covers: no background traffic (a leader's recorded trajectory is not a constraint of its DP), no
// trip-time budget (its cost is the horizon DP's, time priced by gamma), no MPC record (it solves no horizons).
void checkOracle(const ScenarioConfig& c) {
  if (c.controller != "oracle") {
    if (!c.oracle_signal_log.empty()) {
      throw ScenarioError("--oracle-signal-log " + c.oracle_signal_log + ": only --controller oracle reads it");
    }
    return;
  }
  if (c.density != "none") {
    throw ScenarioError("--controller oracle: --density " + c.density +
                        ": the oracle knows no background traffic; expected none");
  }
  if (c.mpc.trip_time_budget_s > 0.0) {
    throw ScenarioError(
        "--controller oracle: --trip-time-budget of seconds: the oracle takes dp-mpc's trip times from its own "
        "start; expected auto, none, reference[+P%] or free-flow[+P%]");
  }
  if (!c.mpc.record_path.empty()) {
    throw ScenarioError("--controller oracle: --record-mpc " + c.mpc.record_path +
                        ": only dp-mpc records its horizons");
  }
}

}  // namespace

RunSummary runScenario(const ScenarioConfig& c) {
  const auto wall0 = std::chrono::steady_clock::now();
  // SUMO looks for its XML schemas and type maps there; without it every run warns.
  if (!std::getenv("SUMO_HOME")) setenv("SUMO_HOME", ECO_SUMO_HOME, 0);
  RunState st;
  RunSummary& sum = st.sum;
  sum.controller = c.controller;
  sum.corridor = c.corridor;
  sum.density = c.density;
  sum.seed = c.seed;
  sum.strict = c.strict;
  if (c.controller != "baseline" && c.controller != "glosa" && c.controller != "eco-approach" &&
      c.controller != "dp-mpc" && c.controller != "oracle") {  // checked before it names a folder
    throw ScenarioError("--controller " + c.controller + ": expected baseline, glosa, eco-approach, dp-mpc or oracle");
  }
  checkOracle(c);
  fs::path out;
  if (!c.out_dir.empty()) out = fs::path(c.out_dir) / c.controller;
  if (!out.empty()) {
    fs::create_directories(out);
    fs::remove(out / "summary.json");  // an old complete summary must not survive a failed run
  }
  try {
    runBody(c, out, st);
  } catch (const std::exception& e) {
    sum.complete = false;
    sum.error = interruptSignal() ? interruptReason(interruptSignal()) : e.what();
    if (st.sim) {
      sum.sim_end_s = st.sim->time_s();
      st.sim->close();
    }
    if (st.trace.f.is_open()) st.trace.f.flush();
    if (!out.empty() && st.geom_ready) {
      try {
        st.signal_log.write(out, st.geom);
      } catch (const std::exception&) {
      }
    }
    sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    try {
      writeSummary(out, sum);
    } catch (const std::exception&) {
    }
    throw ScenarioError(c.controller + " on " + c.corridor + ": " + sum.error);
  }
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sum.real_time_factor = sum.wall_s > 0.0 ? sum.travel_time_s / sum.wall_s : 0.0;
  writeSummary(out, sum);
  return sum;
}

}  // namespace eco::cosim
