#include "mpc/dp_mpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/arrival_target.hpp"
#include "dp/corridor_relax.hpp"
#include "dp/transition.hpp"
#include "model/spatial_step.hpp"

namespace eco::mpc {

DpMpc::DpMpc(const route::Route& route, const dp::GridSpec& grid, const model::VehicleParams& vp,
             const dp::DpSettings& settings, dp::RouteValue terminal, dp::Backend backend,
             const LookaheadOptions* lookahead, const dp::CorridorOptions* corridor)
    : route_(route),
      grid_(grid),
      vp_(vp),
      settings_(settings),
      terminal_(std::move(terminal)),
      solver_(dp::makeSolver(backend, grid, vp)) {
  solver_->setKeepTables(false);  // the MPC needs the first command only (Policy::first_command)
  if (lookahead && corridor) throw std::invalid_argument("dp-mpc: the look-ahead DP and the corridor DP exclude each other");
  if (lookahead) lookahead_ = std::make_unique<Lookahead>(route_, grid_, vp_, settings_, backend, *lookahead);
  if (corridor) {
    corridor_options_ = *corridor;
    corridor_ = std::make_unique<dp::CorridorDp>(route_, grid_, vp_, settings_, *corridor);
    corridor_->setRelax(dp::makeCorridorRelax(backend));  // on the GPU with the cuda backend
  }
}

double DpMpc::minimumTimeArrival_s(int station, float v_mps, double t_s,
                                   const std::vector<dp::CorridorSignal>& signals) const {
  if (!corridor_) throw std::logic_error("dp-mpc: minimumTimeArrival_s without a corridor DP");
  return dp::minimumTimeArrival_s(route_, grid_, vp_, settings_, corridor_options_, station, v_mps, t_s, signals);
}

double DpMpc::solveCorridor(int station, double t_s, const std::vector<dp::CorridorSignal>& signals,
                            double arrival_deadline_s, double reference_arrival_s) {
  if (!corridor_) throw std::logic_error("dp-mpc: solveCorridor without a corridor DP");
  corridor_->solve(station, t_s, signals, arrival_deadline_s, reference_arrival_s);
  return corridor_->lastSolveMs();
}

double DpMpc::solveTrip(int station, double t_s, float v_mps, float soc,
                        const std::vector<dp::CorridorSignal>& signals, const TripOracleOptions& options) {
  trip_ = std::make_unique<TripOracle>(route_, grid_, vp_, settings_, terminal_, solver_->backend(), options);
  return trip_->solve(station, t_s, v_mps, soc, signals);
}

float DpMpc::forecastHorizon_s() const {
  return lookahead_ ? std::max(lookahead_->forecast_s(), grid_.tf_s()) : grid_.tf_s();
}

namespace {

// Whether a station first .. last (clamped to the route) holds a signal.
bool signalWithin(const route::Route& route, int first, double last) {
  const int end = static_cast<int>(std::min<double>(last, route.stations() - 1));
  for (int k = first; k <= end; ++k) {
    if (route.feature[k] == route::Feature::kSignal) return true;
  }
  return false;
}

}  // namespace

void DpMpc::buildProblem(const MpcInput& in, bool follow_leader, MpcOutput* out) {
  const dp::CarState x{in.v_mps, in.soc, 0.0f};
  if (trip_) {  // the oracle: its true windows, its whole-trip value beyond the horizon
    dp::buildHorizonProblem(route_, in.station, in.t_s, trip_->forecastAt(in.t_s, in.spat.horizon_s), terminal_,
                            grid_, settings_, x, &problem_);
    trip_->setTerminal(&problem_);
    out->leader_positions = 0;
    return;
  }
  dp::buildHorizonProblem(route_, in.station, in.t_s, in.spat, terminal_, grid_, settings_, x, &problem_);
  if (lookahead_) lookahead_->setTerminal(in.station, in.t_s, in.spat, x, &problem_);
  if (corridor_ && corridor_->solved() && in.use_corridor) corridor_->addToTerminal(&problem_);
  out->leader_positions = 0;
  if (!follow_leader) return;
  LeaderState ls;
  ls.gap_m = in.leader.gap_m;
  ls.speed_mps = in.leader.speed_mps;
  ls.accel_mps2 = in.leader.accel_mps2;
  ls.speed_cap_mps = *std::max_element(problem_.v_max_mps.begin(), problem_.v_max_mps.end());
  ls.release_s = in.leader.release_s - in.t_s;
  const LeaderPrediction pred(ls, grid_.tf_s());
  out->leader_positions = applyLeaderConstraint(pred, FollowRule{}, route_, in.leader.ahead_m, &problem_);
  if (signalWithin(route_, in.station + 1, in.station + problem_.n_steps + pace_.signal_range_m / grid_.dd_m)) {
    addPaceCost(pred, FollowRule{}, pace_, in.leader.ahead_m, &problem_);
  }
}

MpcOutput DpMpc::step(const MpcInput& in) {
  MpcOutput out;
  const auto t0 = std::chrono::steady_clock::now();
  buildProblem(in, in.leader.present, &out);
  solver_->solveInto(problem_, &policy_);
  if (out.leader_positions > 0 && !policy_.first_command.feasible) {
    buildProblem(in, false, &out);
    out.leader_relaxed = true;
    solver_->solveInto(problem_, &policy_);
  }
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.status = policy_.status;
  out.violation = policy_.violation;
  if (policy_.status != dp::SolveStatus::kInitialOutOfGrid) {
    out.cmd = policy_.first_command;
    out.plan_incomplete = !policy_.feasible && out.cmd.feasible;
    if (out.cmd.feasible) {
      const model::StepResult r =
          model::spatialStep(vp_, in.v_mps, out.cmd.t_eng_nm, out.cmd.t_bsg_nm, problem_.grade_rad[0], grid_.dd_m,
                             problem_.end_feature[0] != dp::kEndNone);
      out.v_target_mps = r.v_next_mps;
    }
  }
  return out;
}

namespace {

const route::FixedTimeSignal& signalById(const std::vector<route::FixedTimeSignal>& signals, int id) {
  for (const auto& s : signals) {
    if (s.id == id) return s;
  }
  throw std::invalid_argument("runRecedingHorizon: signal " + std::to_string(id) + " has no program");
}

// Phase of a fixed-time signal at time t: 0 green, 1 yellow, 2 red; *next_green_s = next green start.
int phaseAt(const route::FixedTimeSignal& sig, double t, double* next_green_s) {
  const double cyc = sig.cycle_s();
  const double start = sig.offset_s + std::floor((t - sig.offset_s) / cyc) * cyc;
  const double u = t - start;
  *next_green_s = u < sig.green_s ? t : start + cyc;
  return u < sig.green_s ? 0 : (u < sig.green_s + sig.yellow_s ? 1 : 2);
}

// Fallback when the horizon is infeasible: the model-feasible grid control with the lowest end speed.
dp::Command fallbackBrake(const dp::GridSpec& g, const model::VehicleParams& vp, float v_mps, float grade_rad,
                          bool may_stop) {
  dp::Command best;
  float v_best = 1e30f;
  for (int ie = 0; ie < g.n_te; ++ie) {
    for (int ib = 0; ib < g.n_tb; ++ib) {
      const model::StepResult r = model::spatialStep(vp, v_mps, g.tEng(ie), g.tBsg(ib), grade_rad, g.dd_m, may_stop);
      if (r.feasible && r.v_next_mps < v_best) {
        v_best = r.v_next_mps;
        best.control = ie * g.n_tb + ib;
        best.t_eng_nm = g.tEng(ie);
        best.t_bsg_nm = g.tBsg(ib);
        best.feasible = true;
      }
    }
  }
  return best;
}

}  // namespace

RunResult runRecedingHorizon(const route::Route& route, const std::vector<route::FixedTimeSignal>& signals,
                             const dp::GridSpec& grid, const model::VehicleParams& vp, const dp::DpSettings& settings,
                             const dp::RouteValue& terminal, float soc_start, dp::Backend backend,
                             const LookaheadOptions* lookahead, const dp::CorridorOptions* corridor,
                             const TripOracleOptions* oracle) {
  DpMpc mpc(route, grid, vp, settings, terminal, backend, lookahead, corridor);
  const double trip_s = (corridor ? corridor->span_s : dp::CorridorOptions{}.span_s) + route.length_m();  // > any trip
  const std::vector<dp::CorridorSignal> programs =
      dp::corridorSignals(dp::forecastFixedTime(route, signals, 0, 0.0, 0.0f, trip_s, settings));
  if (corridor) mpc.solveCorridor(0, 0.0, programs);
  if (oracle) mpc.solveTrip(0, 0.0, 0.0f, soc_start, programs, *oracle);
  RunResult res;
  RunPoint pt;
  pt.soc = soc_start;
  const int last = route.stations() - 1;
  double solve_sum = 0.0;
  for (int s = 0; s < last; ++s) {
    MpcInput in;
    in.station = s;
    in.t_s = pt.t_s;
    in.v_mps = pt.v_mps;
    in.soc = pt.soc;
    in.spat = dp::forecastFixedTime(route, signals, s, pt.t_s, pt.v_mps, mpc.forecastHorizon_s(), settings);
    const MpcOutput o = mpc.step(in);
    solve_sum += o.solve_ms;
    res.solve_ms_max = std::max(res.solve_ms_max, o.solve_ms);
    const bool may_stop = route.feature[s + 1] != route::Feature::kNone;
    dp::Command cmd = o.cmd;
    pt.feasible = o.status == dp::SolveStatus::kOk && cmd.feasible;
    if (!pt.feasible) {
      ++res.infeasible_steps;
      cmd = fallbackBrake(grid, vp, pt.v_mps, route.grade_rad[s], may_stop);
      if (!cmd.feasible) {
        throw std::runtime_error("runRecedingHorizon: route '" + route.name + "' station " + std::to_string(s) +
                                 ": no model-feasible control at v = " + std::to_string(pt.v_mps) + " m/s");
      }
    }
    pt.t_eng_nm = cmd.t_eng_nm;
    pt.t_bsg_nm = cmd.t_bsg_nm;
    pt.solve_ms = o.solve_ms;
    res.points.push_back(pt);
    // Plant: the model over dd, with the battery at the measured SoC.
    const model::StepResult r =
        model::spatialStep(vp, pt.v_mps, cmd.t_eng_nm, cmd.t_bsg_nm, route.grade_rad[s], grid.dd_m, may_stop);
    float i_a = 0.0f;
    if (!model::batteryCurrent_a(vp, pt.soc, r.bat_power_w, &i_a))
      i_a = r.bat_power_w > 0 ? vp.bat_max_discharge_a : -vp.bat_max_charge_a;
    RunPoint nx;
    nx.station = s + 1;
    nx.v_mps = r.v_next_mps;
    nx.soc = model::socAfter(vp, pt.soc, i_a, r.dt_s);
    nx.t_s = pt.t_s + r.dt_s;
    nx.fuel_g = pt.fuel_g + r.fuel_g;
    if (r.v_next_mps == 0.0f) ++res.stops;
    if (route.feature[s + 1] == route::Feature::kSignal) {
      double next_green = 0.0;
      const int phase = phaseAt(signalById(signals, route.signal_id[s + 1]), nx.t_s, &next_green);
      if (r.v_next_mps == 0.0f) {
        // Standing at the line until the true green; start-stop restart, aux load on the battery.
        nx.wait_s = next_green - nx.t_s;
        if (nx.wait_s > 0.0) {
          float i_aux = 0.0f;
          model::batteryCurrent_a(vp, nx.soc, vp.aux_power_w, &i_aux);
          nx.soc = model::socAfter(vp, nx.soc, i_aux, static_cast<float>(nx.wait_s));
          nx.fuel_g += vp.eng_restart_fuel_g;
          nx.t_s = next_green;
        }
      } else if (phase == 2) {
        ++res.red_violations;
      }
    }
    pt = nx;
  }
  res.points.push_back(pt);
  res.fuel_g = pt.fuel_g;
  res.travel_time_s = pt.t_s;
  res.soc_end = pt.soc;
  res.solve_ms_mean = last > 0 ? solve_sum / last : 0.0;
  return res;
}

}  // namespace eco::mpc
