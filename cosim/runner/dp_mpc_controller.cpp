// dp-mpc as the scenario runner drives it (controllers.hpp): the MPC (mpc/config.hpp's makeDpMpc) on the
// ego's route, fed from SUMO's measurements, its command turned into a speed profile and capped by the
// safety filter.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "cosim/runner/controllers.hpp"
#include "cosim/runner/leader_follow.hpp"
#include "cosim/runner/oracle_timings.hpp"
#include "mpc/config.hpp"
#include "mpc/mpc_record.hpp"

namespace eco::cosim {
namespace {

constexpr double kSnap_m = 3.0;             // standing this close to the next station counts as being at it
constexpr double kStandingSpeed_mps = 0.5;  // below this the car is waiting
constexpr double kStopMargin_m = 0.5;       // a planned stop ends this far before the stop line
constexpr double kStopSignServed_s = 1.0;   // standing at a stop sign this long serves it
constexpr double kFilterRange_m = 150.0;    // signals farther than this are the DP's business only
constexpr double kProfileDecelMax_mps2 = 4.5;
// A stop planned at a line from a crawl (a queue that moved up; the car behind a stop sign's queue) is closed
// up as a driver does: at up to this speed, braking at kCloseUpDecel_mps2 to the line. The plan's one step
// into the stop stands for a v^2-linear glide that the DP did not choose for its time (1 m/s over 8 m:
// 16 s, with the engine on); below its lowest moving speed between lines (DpSettings::v_min_moving_mps) the
// DP has no other way to reach the line.
constexpr double kCloseUpSpeed_mps = 4.0;
constexpr double kCloseUpDecel_mps2 = 1.5;
// The fallback's eco-approach: towards a signal not green at arrival, brake at this rate to stop at its line
// (harder only where the car is already closer than this rate needs).
constexpr double kEcoApproachDecel_mps2 = 2.0;
constexpr double kSpatTolerance_s = 0.5;    // a green window moved by more than this is a changed forecast
constexpr double kCorridorResolve_s = 15.0;  // the corridor DP's re-solve period while an actuated signal is ahead
constexpr double kRepeatUntil_s = 86400.0;   // the oracle: an actuated signal's last logged cycle repeats up to this

using eco::route::Feature;
using eco::route::GreenWindow;
using eco::route::SpatForecast;

const SignalWindows* signalAt(const std::vector<SignalWindows>& signals, int route_signal_id) {
  for (const auto& w : signals) {
    if (w.route_signal_id == route_signal_id) return &w;
  }
  return nullptr;
}

// Whether the nearest signal shows green at t_s (absolute), from the whole span's windows where t_s lies beyond
// the step's.
bool nearestGreenAt(const ControlInput& in, double t_s) { return isGreenAt(in.signalsBefore(t_s).front(), t_s); }

// Whether the nearest signal lets the car cross on arrival at its present speed (green at arrival, or
// green now and a step away).
bool passable(const ControlInput& in, double v_mps) {
  const SignalWindows& w = in.signals.front();
  const double t_arr = in.t_s + w.distance_m / std::max(v_mps, 0.1);
  return nearestGreenAt(in, t_arr) ||
         (isGreenState(w.state_now) && w.distance_m < std::max(v_mps, 0.1) * in.dt_s * 3.0);
}

// The windows of ws before cut, clipped at it.
std::vector<GreenWindow> clippedAt(const std::vector<GreenWindow>& ws, double cut_s) {
  std::vector<GreenWindow> out;
  for (const auto& w : ws) {
    if (w.start_s < cut_s) out.push_back({w.start_s, std::min(w.end_s, cut_s)});
  }
  return out;
}

// Whether the windows of b differ from those of a (the forecast of the last solve) before a's horizon end
// (beyond it a's windows were clipped and say nothing): a window start or end moved by more than
// kSpatTolerance_s, or a signal is new.
bool changed(const SpatForecast& a, const SpatForecast& b, double a_end_s) {
  const double cut = a_end_s - kSpatTolerance_s;
  for (const auto& sb : b.signals) {
    const eco::route::SignalForecast* sa = a.find(sb.signal_id);
    if (!sa) return true;
    // Windows of a that have ended before b was made do not count.
    std::vector<GreenWindow> wa_live;
    for (const auto& w : clippedAt(sa->green, cut)) {
      if (w.end_s > b.t_now_s + kSpatTolerance_s) wa_live.push_back({std::max(w.start_s, b.t_now_s), w.end_s});
    }
    std::vector<GreenWindow> wb_live;
    for (const auto& w : clippedAt(sb.green, cut)) wb_live.push_back({std::max(w.start_s, b.t_now_s), w.end_s});
    if (wa_live.size() != wb_live.size()) return true;
    for (size_t k = 0; k < wa_live.size(); ++k) {
      if (std::fabs(wa_live[k].start_s - wb_live[k].start_s) > kSpatTolerance_s ||
          std::fabs(wa_live[k].end_s - wb_live[k].end_s) > kSpatTolerance_s) {
        return true;
      }
    }
  }
  return false;
}

eco::route::Route egoRoute(const RouteGeometry& g, double dd_m) {
  return eco::route::buildRoute(g.toRouteSpec("ego_route", dd_m));
}

mpc::DpMpcContext contextOf(const params::VehicleConfig& cfg, float soc_start) {
  mpc::DpMpcContext context;
  context.vehicle = cfg.vehicle;
  context.soc_start = soc_start;
  context.soc_correction_efficiency = cfg.plant.soc_correction_efficiency;
  return context;
}

class DpMpcController final : public EgoController {
 public:
  DpMpcController(const RouteGeometry& g, const params::VehicleConfig& cfg, const mpc::DpMpcConfig& config,
                  float soc_start, double corridor_forecast_s, const OracleOptions* oracle)
      : config_(config),
        corridor_forecast_s_(corridor_forecast_s),
        route_(egoRoute(g, config.dd_m)),
        oracle_(oracle != nullptr) {
    if (oracle) {
      for (const auto& s : g.signals) oracle_entry_s_.push_back(oracleYellowEntry_s(s.position_m));
      if (!oracle->signal_log.empty()) {
        logged_ = readLoggedTimings(oracle->signal_log, g, kRepeatUntil_s, oracle_entry_s_);
      }
      oracle_log_ = oracle->signal_log;
    }
    const mpc::DpMpcContext context = contextOf(cfg, soc_start);
    mpc::resolveGamma(&config_, route_, context);  // the record holds the gamma the DP uses
    mpc_ = mpc::makeDpMpc(config_, route_, context);
    if (!config_.record_path.empty()) openRecord(g, context);
    for (const auto& s : g.signals) signal_pos_m_.push_back(s.position_m);
    // Where each feature's stop line really is: the Route puts it on the nearest station (up to dd/2 off),
    // but a stop must end before the real line (SUMO checks that one).
    line_m_.assign(route_.stations(), -1.0);
    for (const auto& s : g.signals) line_m_[route_.stationOf(static_cast<float>(s.position_m))] = s.position_m;
    for (const auto& s : g.stop_signs) line_m_[route_.stationOf(static_cast<float>(s.position_m))] = s.position_m;
  }

  const char* name() const override { return oracle_ ? "oracle" : "dp-mpc"; }

  void finish() override {
    if (!record_.is_open()) return;
    mpcrec::writeEnd(record_, recorded_solves_);
    record_.close();
    if (!record_) {
      throw std::runtime_error(config_.record_path + ": write failed (disk full?): the MPC record is cut short");
    }
  }

  // A run that failed (or a caller that drives the controller itself) still gets a record that says how many
  // solves it holds; only a killed process or a failed write leaves one without its end line.
  ~DpMpcController() override {
    if (record_.is_open()) mpcrec::writeEnd(record_, recorded_solves_);
  }

  ControlOutput step(const ControlInput& in) override {
    ControlOutput out;
    bool hold = false;
    const int st = stationOf(in, &hold);
    if (st >= route_.stations() - 1) return out;  // the last metres: SUMO's driver brings it home
    // Standing behind a leader that does not admit the next station yet: wait (the DP's horizon starts
    // moving, it cannot wait at its own start).
    hold = hold || leaderHolds(in, reachOf(st + 1), route_.v_max_mps[st], mpc_->grid().tf_s(),
                               mpc_->settings().accel_max_mps2);
    if (!hold) {
      std::optional<SpatForecast> spat;
      if (needsSolve(in, st, &spat)) solveAt(in, st, std::move(spat), &out);
    }
    // A horizon without a feasible solution hands the step to SUMO's driver and the baseline split, but
    // the safety filter below still caps SUMO's speed: in strict mode SUMO's driver has no red-light and no
    // safe-speed check of its own (scenario.urban.light.dp-mpc crossed TL02 in red on such a fallback).
    const bool fallback = infeasible_ && !hold;
    double v_cmd = 0.0;
    if (fallback) {
      v_cmd = in.ego.speed_without_traci_mps;
      if (ecoApproach(in, &v_cmd)) out.filter = "eco_approach";
    } else if (!hold) {
      v_cmd = profileSpeed(in, st);
      out.v_target_mps = std::max(0.0, static_cast<double>(v_target_));
      out.split = split_;
    }
    // The route's limit here and one step on.
    const int last = route_.stations() - 1;
    v_cmd = std::min(v_cmd, static_cast<double>(std::min(route_.v_max_mps[st], route_.v_max_mps[std::min(st + 1, last)])));
    capForLeader(in.leader, config_.filter_decel_mps2, in.dt_s, &v_cmd, &out.filter);
    if (!fallback) capForFollowRule(in.leader, in.dt_s, &v_cmd, &out.filter);
    capForSignal(in, &v_cmd, &out.filter);
    if (fallback && out.filter.empty()) return out;  // nothing to cap: SUMO's driver as it is
    out.speed_cmd_mps = std::max(0.0, v_cmd);
    if (hold) out.split.reset();
    return out;
  }

 private:
  double dd_m() const { return route_.dd_m; }
  double lineOf(int k) const { return line_m_[k] >= 0.0 ? line_m_[k] : k * dd_m(); }
  // Where the car has reached station k: its position, or its feature's line where that lies beyond it (a
  // feature sits on its nearest station; between the station and the line the car is still before it).
  double reachOf(int k) const { return std::max(k * dd_m(), lineOf(k)); }

  // The station the car is at: stations with a stop line count as passed only once the car is across the
  // real line. *hold: standing at the next station's line, which holds the car (a stop sign not yet served,
  // a signal not green).
  int stationOf(const ControlInput& in, bool* hold) {
    const int last = route_.stations() - 1;
    const double d = in.distance_m;
    int st = std::clamp(static_cast<int>(std::floor(d / dd_m() + 1e-6)), 0, last);
    const auto has = [&](int k) { return k >= 0 && k <= last && route_.feature[k] != Feature::kNone; };
    if (st < last && has(st + 1) && line_m_[st + 1] >= 0.0 && line_m_[st + 1] <= d) ++st;
    if (st > 0 && has(st) && line_m_[st] > d) --st;
    // A stop sign served stays passed while the car creeps to its line: planned again from before the line,
    // the car would be stopped there once more at every step it moves (a stop-go chatter, a restart each).
    if (st < last && served_stop_ == st + 1 && lineOf(st + 1) - d < kSnap_m) return st + 1;
    // Standing just before the next station: the car is there, unless that station holds it.
    if (st < last && lineOf(st + 1) - d < kSnap_m && in.ego.speed_mps < kStandingSpeed_mps) {
      *hold = holdsAt(in, st + 1);
      if (!*hold) ++st;
    }
    return st;
  }

  // Whether station k's feature holds the car standing at its line: a stop sign until the car has stood
  // there kStopSignServed_s, a signal until it is green (the DP's time jump).
  bool holdsAt(const ControlInput& in, int k) {
    const Feature f = route_.feature[k];
    if (f == Feature::kNone) return false;
    if (f == Feature::kStopSign) {
      if (served_stop_ == k) return false;
      stop_wait_s_ += in.dt_s;
      if (stop_wait_s_ < kStopSignServed_s) return true;
      served_stop_ = k;
      stop_wait_s_ = 0.0;
      return false;
    }
    const SignalWindows* w = signalAt(in.signals, route_.signal_id[k]);
    return !(w && (isGreenState(w->state_now) || isGreenAt(*w, in.t_s)));
  }

  // Re-solve at every station, and between stations (at most every resolve_interval_s) while standing or
  // when the SPaT forecast changed (an actuated green extended, a signal came into range). *spat: the
  // forecast read to decide, when one was.
  bool needsSolve(const ControlInput& in, int st, std::optional<SpatForecast>* spat) {
    const bool interval_ok = in.t_s - solve_t_s_ >= config_.resolve_interval_s - 1e-9;
    if (!have_plan_ || st != station_) return true;
    if (!interval_ok) return false;
    *spat = forecastFor(in, st);
    return in.ego.speed_mps < kStandingSpeed_mps || changed(last_spat_, **spat, solve_t_s_ + mpc_->forecastHorizon_s());
  }

  // Solves the horizon from station st (spat: the forecast already read, else read now) and keeps its command.
  void solveAt(const ControlInput& in, int st, std::optional<SpatForecast> spat, ControlOutput* out) {
    double oracle_ms = 0.0;  // the oracle's one solve counts as this step's (the run's solver ms max)
    if (oracle_) {
      if (!mpc_->trip()) oracle_ms = solveOracle(in, st);
    } else if (mpc_->corridor()) {
      out->corridor_solved = updateCorridor(in, st, &out->corridor_ms);
      if (out->corridor_solved && deadline_s_ < dp::kNoDeadline_s) out->arrival_deadline_s = deadline_s_;
      if (out->corridor_solved && reference_s_ > dp::kNoReference_s) out->reference_arrival_s = reference_s_;
    }
    mpc::MpcInput mi;
    mi.station = st;
    mi.t_s = in.t_s;
    mi.v_mps = static_cast<float>(in.ego.speed_mps);
    mi.soc = in.soc;
    // The horizon holds the leader's predicted motion (mpc/leader_constraint.hpp); the corridor DP's value,
    // a free-road schedule, is left out behind it (docs/CONTROLLER.md, "Following a leader").
    mi.use_corridor = !in.leader.present;
    mi.leader = leaderInput(in, st * dd_m());
    mi.spat = spat ? std::move(*spat) : forecastFor(in, st);
    last_spat_ = mi.spat;
    out->solved = true;
    station_ = st;
    solve_t_s_ = in.t_s;
    try {
      const mpc::MpcOutput mo = mpc_->step(mi);
      out->solve_ms = mo.solve_ms + oracle_ms;
      recordSolve(mi, mo);
      infeasible_ = !mo.cmd.feasible;
      out->leader_constrained = mo.leader_positions > 0;
      out->leader_relaxed = mo.leader_relaxed;
      if (infeasible_) out->infeasible_cause = infeasibleCause(in);
      out->plan_incomplete = mo.plan_incomplete;
      if ((infeasible_ || mo.plan_incomplete) && std::getenv("ECO_DEBUG_MPC")) {
        std::fprintf(stderr, "dp-mpc t=%.1f station %d v=%.2f: infeasible (%s)\n", in.t_s, st, in.ego.speed_mps,
                     mo.violation.empty() ? dp::toString(mo.status) : mo.violation.c_str());
      }
      if (!infeasible_) {
        v_target_ = mo.v_target_mps;
        split_ = SplitCommand{mo.cmd.t_eng_nm, mo.cmd.t_bsg_nm};
        have_plan_ = true;
      }
    } catch (const std::invalid_argument& e) {
      // A horizon the builder rejects (e.g. a signal of the window without forecast): fall back, say why.
      infeasible_ = true;
      out->infeasible_cause = "rejected";
      if (!warned_) std::fprintf(stderr, "dp-mpc at t=%.1f s, station %d: %s (falling back)\n", in.t_s, st, e.what());
      warned_ = true;
    }
    out->infeasible = infeasible_;
  }

  // The planned speed profile to the next station: v^2 linear in distance towards the DP's speed there (to
  // the real stop line for a planned stop, and at least to the real line of its feature: between a station
  // and its feature's line further on the car is still before that station), as the speed for the next
  // SUMO step.
  double profileSpeed(const ControlInput& in, int st) const {
    const double d = in.distance_m, v = in.ego.speed_mps;
    double s_t = reachOf(st + 1);
    const double v_t = std::max(0.0, static_cast<double>(v_target_));
    if (v_t < 0.05 && route_.feature[st + 1] != Feature::kNone) s_t = lineOf(st + 1) - kStopMargin_m;
    const double rem = std::max(s_t - d, 0.3);
    // Within SUMO's default vType limits (accel 2.6, decel 4.5 m/s^2), so SUMO does not trim the command
    // when the car re-aims from behind the DP's schedule; the DP itself plans within its comfort limits.
    const double a =
        std::clamp((v_t * v_t - v * v) / (2.0 * rem), -kProfileDecelMax_mps2, mpc::kProfileAccelMax_mps2);
    if (v_t < 0.05 && s_t - d < 0.3) return 0.0;
    const double v_profile = a * in.dt_s + std::sqrt(a * a * in.dt_s * in.dt_s + v * v);
    if (!(v_t < 0.05 && v < kCloseUpSpeed_mps)) return v_profile;
    const double v_close = std::min(kCloseUpSpeed_mps, std::sqrt(2.0 * kCloseUpDecel_mps2 * std::max(s_t - d, 0.0)));
    return std::max(v_profile, std::min(v_close, v + mpc::kProfileAccelMax_mps2 * in.dt_s));
  }

  // The safety filter's signal rule: before the nearest signal within kFilterRange_m, stop unless the car
  // arrives inside a green window at its commanded speed (or it is green now and a few steps away, or
  // yellow and too close to stop). The arrival is judged only where the stopping speed binds: a far arrival
  // of a slow command would otherwise read past the step's forecast.
  void capForSignal(const ControlInput& in, double* v_cmd, std::string* filter) const {
    const double b = config_.filter_decel_mps2, v = in.ego.speed_mps;
    if (in.signals.empty() || in.signals.front().distance_m > kFilterRange_m) return;
    const SignalWindows& w = in.signals.front();  // the nearest only: the car must stop there first anyway
    const double cap = stoppingSpeed(w.distance_m - kStopMargin_m, b, in.dt_s);
    if (!(cap < *v_cmd)) return;
    const double t_arr = in.t_s + w.distance_m / std::max(*v_cmd, 0.1);
    const bool green_now =
        isGreenState(w.state_now) || (isYellowState(w.state_now) && v * v / (2.0 * b) >= w.distance_m);
    const bool ok = nearestGreenAt(in, t_arr) || (green_now && w.distance_m < std::max(*v_cmd, v) * in.dt_s * 3.0);
    if (ok) return;
    *v_cmd = cap;
    *filter = "signal";
  }

  // The fallback's safe eco-approach: towards a signal the car cannot pass at its speed, cap the speed so that
  // braking at kEcoApproachDecel_mps2 stops it at the line (SUMO's driver would drive at the limit into the
  // red until its own red-light check brakes). True when it capped v_cmd. As in capForSignal, the arrival is
  // judged only where the cap binds.
  bool ecoApproach(const ControlInput& in, double* v_cmd) const {
    if (in.signals.empty()) return false;
    const double cap = stoppingSpeed(in.signals.front().distance_m - kStopMargin_m, kEcoApproachDecel_mps2, in.dt_s);
    if (cap >= *v_cmd || passable(in, std::max(in.ego.speed_mps, *v_cmd))) return false;
    *v_cmd = cap;
    return true;
  }

  // Why the horizon had no feasible control (ControlOutput::infeasible_cause).
  std::string infeasibleCause(const ControlInput& in) const {
    const double reach_m = (mpc_->grid().n_steps + 1) * route_.dd_m;
    for (const auto& w : in.signalsBefore(in.t_s + config_.tf_s)) {
      if (w.route_signal_id < 0 || w.distance_m < 0.0) continue;
      if (w.distance_m > reach_m) break;
      const double v = in.ego.speed_mps;
      const double stop_m = v * v / (2.0 * std::fabs(mpc_->settings().accel_min_mps2));
      const bool green_in_axis = std::any_of(w.green.begin(), w.green.end(), [&](const GreenWindow& g) {
        return g.start_s < in.t_s + config_.tf_s && g.end_s > in.t_s;
      });
      if (!green_in_axis) return "signal_no_green";
      if (stop_m > w.distance_m - kStopMargin_m) return "signal_cannot_stop";
      return "signal_window";
    }
    return "no_signal";
  }

  // The corridor DP from station st, solved at the first solve, again every kCorridorResolve_s while an
  // actuated signal lies ahead (its conservative windows move; fixed-time windows are exact for the trip),
  // and as soon as a signal that SUMO did not report at the last solve is reported (SUMO's getNextTLS sees
  // about 3 km ahead: mixed's TL03-TL05 are not in it at the start).
  // Returns whether it solved, and its time in *ms_out.
  bool updateCorridor(const ControlInput& in, int st, double* ms_out) {
    const bool newly_reported = std::any_of(corridor_unreported_.begin(), corridor_unreported_.end(),
                                            [&](int id) { return signalAt(in.signals, id) != nullptr; });
    if (corridor_t_s_ > -1e8 && !newly_reported &&
        (!corridor_actuated_ || in.t_s - corridor_t_s_ < kCorridorResolve_s)) {
      return false;
    }
    const std::vector<dp::CorridorSignal> sigs = corridorSignals(in, st);
    if (deadline_s_ < 0.0) setTripTimes(in, st, sigs);
    const double ms = mpc_->solveCorridor(st, in.t_s, sigs, deadline_s_, reference_s_);
    corridor_t_s_ = in.t_s;
    if (record_.is_open()) {
      mpcrec::writeCorridor(record_, mpcrec::CorridorSolve{st, in.t_s, sigs, deadline_s_, reference_s_});
    }
    if (std::getenv("ECO_DEBUG_CORRIDOR")) printCorridorPlan(in, st, ms);
    *ms_out = ms;
    return true;
  }

  // The trip's arrival deadline and reference arrival, set at the first corridor solve: the budget when one is
  // given; the arrival target (the minimum-time trip from here plus the slack, dp/arrival_target.hpp); the
  // reference trip (an ordinary driver's through these signals, dp/reference_trip.hpp: no second before its
  // arrival counts, the deadline its trip plus the tolerance); else none.
  void setTripTimes(const ControlInput& in, int st, const std::vector<dp::CorridorSignal>& sigs) {
    deadline_s_ = dp::kNoDeadline_s;
    if (config_.trip_time_budget_s > 0.0) {
      deadline_s_ = in.t_s + config_.trip_time_budget_s;
    } else if (config_.arrival_slack >= 0.0) {
      const double t_min_s =
          mpc_->minimumTimeArrival_s(st, static_cast<float>(in.ego.speed_mps), in.t_s, sigs);
      deadline_s_ = dp::arrivalTarget_s(in.t_s, t_min_s, config_.arrival_slack);
      std::fprintf(stderr, "%s: arrival target %.1f s from t=%.1f s (minimum-time trip %.1f s, slack %.0f %%)\n",
                   name(), deadline_s_ - in.t_s, in.t_s, t_min_s - in.t_s, 100.0 * config_.arrival_slack);
    } else if (config_.reference_tolerance >= 0.0) {
      setReferenceTrip(in, st, sigs);
    }
  }

  // The reference trip from here (dp/reference_trip.hpp) and its deadline, where it tells the plan something:
  // known at every signal it meets, and slower than the fastest trip plus the tolerance (no plan can beat a
  // reference within it by more than that).
  void setReferenceTrip(const ControlInput& in, int st, const std::vector<dp::CorridorSignal>& sigs) {
    const float v_mps = static_cast<float>(in.ego.speed_mps);
    const dp::ReferenceTrip ref = dp::referenceTrip(route_, line_m_, st, v_mps, in.t_s, sigs);
    if (!ref.known) {  // early by the waits it did not know: a price against it would hurry the car
      std::fprintf(stderr, "%s: no reference trip (%.1f s from t=%.1f s, past a signal's known windows)\n", name(),
                   ref.arrival_s - in.t_s, in.t_s);
      return;
    }
    const double t_min_s = mpc_->minimumTimeArrival_s(st, v_mps, in.t_s, sigs);
    if (ref.arrival_s <= dp::arrivalTarget_s(in.t_s, t_min_s, config_.reference_tolerance)) {
      std::fprintf(stderr, "%s: no reference trip (%.1f s from t=%.1f s, within %.0f %% of the fastest, %.1f s)\n",
                   name(), ref.arrival_s - in.t_s, in.t_s, 100.0 * config_.reference_tolerance, t_min_s - in.t_s);
      return;
    }
    reference_s_ = ref.arrival_s;
    deadline_s_ = dp::arrivalTarget_s(in.t_s, reference_s_, config_.reference_tolerance);
    std::fprintf(stderr, "%s: reference trip %.1f s from t=%.1f s, late after %.1f s (+%.0f %%)\n", name(),
                 reference_s_ - in.t_s, in.t_s, deadline_s_ - in.t_s, 100.0 * config_.reference_tolerance);
  }

  // The oracle's whole-trip DP from here, once: every signal's true timings (a fixed-time program's from the
  // bridge, an actuated one's from the first run's log), each green with its permissive yellow at the limit.
  // Throws std::runtime_error where an actuated signal has no log, so the run fails with the reason instead of
  // driving a wrong optimum. Returns its wall time, ms.
  double solveOracle(const ControlInput& in, int st) {
    std::vector<dp::CorridorSignal> sigs = corridorSignals(in, st);
    // dp-mpc's trip times from the same start and the same forecast: its price of time, the oracle's too
    mpc::TripOracleOptions options;
    if (mpc_->corridor()) {
      setTripTimes(in, st, sigs);
      options.arrival_deadline_s = deadline_s_;
      options.reference_arrival_s = reference_s_;
      options.late_cost_per_s = static_cast<float>(config_.late_cost_per_s);
    }
    for (dp::CorridorSignal& c : sigs) {
      const SignalWindows* w = signalAt(in.fullSpan(), c.signal_id);
      if (w && w->exact) {
        addYellowEntry(&c, yellowIntervals(w->phases, in.t_s), oracle_entry_s_.at(c.signal_id));
        continue;
      }
      const std::string tls = w ? w->tls_id : "route signal " + std::to_string(c.signal_id);
      if (oracle_log_.empty()) {
        throw std::runtime_error("oracle: signal " + tls +
                                 " is actuated (or not reported): give --oracle-signal-log FILE, the signals.csv "
                                 "of a first run of the same scenario");
      }
      c = logged_.at(c.signal_id);
      if (c.green.empty()) {
        throw std::runtime_error("oracle: --oracle-signal-log " + oracle_log_ + ": no green of signal " + tls +
                                 " logged");
      }
    }
    const double ms = mpc_->solveTrip(st, in.t_s, static_cast<float>(in.ego.speed_mps), in.soc, sigs, options);
    const mpc::TripOracle& t = *mpc_->trip();
    const dp::HorizonTrajectory plan = t.plan();
    std::fprintf(stderr, "oracle: trip DP of %d steps x %d time nodes solved in %.1f s; its plan: cost %.2f, "
                 "%s, arrival %.1f s, fuel %.1f g, SoC %.4f; %d green windows beyond the slots\n",
                 t.problem().n_steps, t.problem().grid.n_t, ms / 1000.0, t.optimalCost(),
                 plan.feasible ? "feasible" : plan.violation.c_str(),
                 plan.points.empty() ? 0.0 : in.t_s + plan.points.back().t_rel_s,
                 plan.points.empty() ? 0.0 : plan.points.back().fuel_g,
                 plan.points.empty() ? 0.0 : plan.points.back().soc, t.droppedWindows());
    return ms;
  }

  // The oracle's permissive yellow at a signal: the entry time at the lane's limit there (addYellowEntry).
  double oracleYellowEntry_s(double position_m) const {
    return yellowEntry_s(route_.v_max_mps[route_.stationOf(static_cast<float>(position_m))], kYellowEntryDecel_mps2);
  }

  // The route's signals after station st with their windows: a fixed-time signal's known over the bridge's
  // whole forecast (ControlInput::fullSpan), an actuated one's over t_f; later, and for a signal not reported,
  // the corridor DP counts it open. Notes which are actuated and which were not reported.
  std::vector<dp::CorridorSignal> corridorSignals(const ControlInput& in, int st) {
    std::vector<dp::CorridorSignal> sigs;
    corridor_actuated_ = false;
    corridor_unreported_.clear();
    const std::vector<SignalWindows>& full = in.fullSpan();
    for (int k = st + 1; k < route_.stations(); ++k) {
      if (route_.feature[k] != Feature::kSignal) continue;
      dp::CorridorSignal c{route_.signal_id[k], {}, in.t_s};
      if (const SignalWindows* w = signalAt(full, c.signal_id)) {
        c.green = w->green;
        c.known_until_s = in.t_s + (w->exact ? corridor_forecast_s_ : config_.tf_s);
        corridor_actuated_ = corridor_actuated_ || !w->exact;
      } else {
        corridor_unreported_.push_back(c.signal_id);
      }
      sigs.push_back(std::move(c));
    }
    return sigs;
  }

  // ECO_DEBUG_CORRIDOR: the corridor DP's own plan from here, arrival at each stop line.
  void printCorridorPlan(const ControlInput& in, int st, double ms) const {
    std::fprintf(stderr, "corridor DP t=%.1f station %d v=%.2f: solved in %.0f ms; plan:", in.t_s, st,
                 in.ego.speed_mps, ms);
    for (const auto& p : mpc_->corridor()->plan(st, static_cast<float>(in.ego.speed_mps), in.t_s)) {
      if (route_.feature[p.station] != Feature::kNone || p.station == route_.stations() - 1)
        std::fprintf(stderr, " [%d m %.1f s %.1f m/s%s]", p.station * 10, p.t_s, p.v_mps,
                     p.wait_s > 0 ? (" wait " + std::to_string(static_cast<int>(p.wait_s))).c_str() : "");
    }
    std::fprintf(stderr, "\n");
  }

  // The SPaT forecast for the horizon from station st: every route signal of the window must be in it;
  // one SUMO did not report (it should not happen) goes in as red, the conservative reading. Signals beyond
  // the window are left out.
  SpatForecast forecastFor(const ControlInput& in, int st) {
    const double horizon_s = mpc_->forecastHorizon_s();
    SpatForecast f = toRouteForecast(in.signalsBefore(in.t_s + horizon_s), in.t_s, horizon_s);
    const int end = std::min(st + std::max(mpc_->grid().n_steps, config_.lookahead_steps), route_.stations() - 1);
    const auto in_window = [&](int id) {
      for (int k = st + 1; k <= end; ++k) {
        if (route_.signal_id[k] == id) return true;
      }
      return false;
    };
    f.signals.erase(std::remove_if(f.signals.begin(), f.signals.end(),
                                   [&](const eco::route::SignalForecast& sf) { return !in_window(sf.signal_id); }),
                    f.signals.end());
    for (int k = st + 1; k <= end; ++k) {
      if (route_.feature[k] != Feature::kSignal || f.find(route_.signal_id[k])) continue;
      f.signals.push_back(eco::route::SignalForecast{route_.signal_id[k], {}});
      const int id = route_.signal_id[k];
      if (!warned_missing_) {
        std::fprintf(stderr, "dp-mpc at t=%.1f s: route signal %d (at %.0f m) not reported by SUMO; taken as red\n",
                     in.t_s, id, id < static_cast<int>(signal_pos_m_.size()) ? signal_pos_m_[id] : -1.0);
      }
      warned_missing_ = true;
    }
    return f;
  }

  // --record-mpc: the header (the MPC's options, the grid's top, the route), then a line per solve.
  void openRecord(const RouteGeometry& g, const mpc::DpMpcContext& context) {
    record_.open(config_.record_path);
    if (!record_) throw std::runtime_error(config_.record_path + ": cannot write the MPC record");
    mpcrec::Header h;
    h.config = config_;
    h.v_max_mps = config_.gridOptions(route_).v_max_mps;
    h.soc_start = context.soc_start;
    h.v_min_moving_mps = mpc_->settings().v_min_moving_mps;
    h.soc_correction_efficiency = context.soc_correction_efficiency;
    h.route = g.toRouteSpec("ego_route", config_.dd_m);
    mpcrec::writeHeader(record_, h);
  }

  void recordSolve(const mpc::MpcInput& mi, const mpc::MpcOutput& mo) {
    if (!record_.is_open()) return;
    mpcrec::Solve r;
    r.in = mi;
    r.status = static_cast<int>(mo.status);
    r.feasible = mo.cmd.feasible;
    r.t_eng_nm = mo.cmd.t_eng_nm;
    r.t_bsg_nm = mo.cmd.t_bsg_nm;
    r.v_target_mps = mo.v_target_mps;
    r.solve_ms = mo.solve_ms;
    mpcrec::writeSolve(record_, r);
    ++recorded_solves_;
    if (!record_) throw std::runtime_error(config_.record_path + ": write failed (disk full?)");
  }

  mpc::DpMpcConfig config_;
  double corridor_forecast_s_;  // the span of the bridge's forecast (SpatOptions::horizon_s)
  eco::route::Route route_;
  std::unique_ptr<mpc::DpMpc> mpc_;
  bool oracle_ = false;                    // the oracle: the whole-trip DP instead of the receding horizon
  std::string oracle_log_;                 // its --oracle-signal-log ("" none)
  std::vector<dp::CorridorSignal> logged_;  // per route signal: its greens as the first run logged them
  std::vector<double> oracle_entry_s_;      // per route signal: the oracle's permissive yellow (oracleYellowEntry_s)
  std::vector<double> signal_pos_m_;
  std::vector<double> line_m_;  // per station: the real stop line of its feature, -1 if none
  int station_ = -1;
  double solve_t_s_ = -1e9;
  SpatForecast last_spat_;                // the forecast of the last solve
  double corridor_t_s_ = -1e9;            // time of the last corridor-DP solve
  bool corridor_actuated_ = false;        // an actuated signal was ahead at that solve
  std::vector<int> corridor_unreported_;  // route signals ahead that SUMO did not report at that solve
  double deadline_s_ = -1.0;              // the trip's arrival deadline (set at the first corridor solve)
  double reference_s_ = dp::kNoReference_s;  // the reference trip's arrival (the same)
  std::ofstream record_;                  // --record-mpc
  long recorded_solves_ = 0;              // solve lines written to it
  bool have_plan_ = false;
  bool infeasible_ = false;
  float v_target_ = 0.0f;
  std::optional<SplitCommand> split_;
  int served_stop_ = -1;
  double stop_wait_s_ = 0.0;
  bool warned_ = false, warned_missing_ = false;
};

}  // namespace

dp::TimePrice resolveDpMpcGamma(const RouteGeometry& geometry, const params::VehicleConfig& cfg, float soc_start,
                                mpc::DpMpcConfig* config) {
  return mpc::resolveGamma(config, egoRoute(geometry, config->dd_m), contextOf(cfg, soc_start));
}

std::unique_ptr<EgoController> makeDpMpcController(const RouteGeometry& geometry, const params::VehicleConfig& cfg,
                                                   const mpc::DpMpcConfig& config, float soc_start,
                                                   double corridor_forecast_s, const OracleOptions* oracle) {
  return std::make_unique<DpMpcController>(geometry, cfg, config, soc_start, corridor_forecast_s, oracle);
}

}  // namespace eco::cosim
