#include "mpc/trip_oracle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/problem_builder.hpp"
#include "dp/transition.hpp"

namespace eco::mpc {

TripOracle::TripOracle(const route::Route& route, const dp::GridSpec& grid, const model::VehicleParams& vp,
                       const dp::DpSettings& settings, const dp::RouteValue& terminal, dp::Backend backend,
                       const TripOracleOptions& options)
    : route_(route),
      horizon_grid_(grid),
      vp_(vp),
      settings_(settings),
      terminal_(terminal),
      backend_(backend),
      options_(options) {
  if (terminal.n_stations != route.stations() || terminal.n_v != grid.n_v || terminal.n_soc != grid.n_soc) {
    throw std::invalid_argument("oracle: the route DP does not match route '" + route.name + "' and the grid");
  }
  if (!(options.axis_factor >= 1.0f) || !(options.axis_extra_s >= 0.0f)) {
    throw std::invalid_argument("oracle: time axis factor " + std::to_string(options.axis_factor) + " / extra " +
                                std::to_string(options.axis_extra_s) + " s: expected >= 1 and >= 0 s");
  }
}

void TripOracle::buildProblem(int station, double t_s, float v_mps, float soc,
                              const std::vector<dp::CorridorSignal>& signals) {
  const int last = route_.stations() - 1;
  if (station < 0 || station >= last) {
    throw std::invalid_argument("oracle: station " + std::to_string(station) + " outside 0 .. " +
                                std::to_string(last - 1) + " of route '" + route_.name + "'");
  }
  // Earliest possible arrival at each station from here (a lower bound: every step at the faster of its two
  // limits plus a speed node), relative to t_s.
  std::vector<double> earliest_s(route_.stations(), 0.0);
  for (int s = station + 1; s <= last; ++s) {
    const float v = std::min(horizon_grid_.vMax(),
                             std::max(route_.v_max_mps[s - 1], route_.v_max_mps[s]) + horizon_grid_.dv_mps);
    earliest_s[s] = earliest_s[s - 1] + route_.dd_m / v;
  }
  dp::GridSpec g = horizon_grid_;
  g.n_steps = last - station;
  const double axis_s = options_.axis_factor * earliest_s[last] + options_.axis_extra_s;
  g.n_t = static_cast<int>(std::ceil(axis_s / g.dt_grid_s)) + 1;
  route::SpatForecast spat;
  spat.t_now_s = t_s;
  spat.horizon_s = g.tf_s();
  dropped_windows_ = 0;
  for (int s = station + 1; s <= last; ++s) {
    if (route_.feature[s] != route::Feature::kSignal) continue;
    const int id = route_.signal_id[s];
    const auto it =
        std::find_if(signals.begin(), signals.end(), [&](const dp::CorridorSignal& c) { return c.signal_id == id; });
    if (it == signals.end()) {
      throw std::invalid_argument("oracle: route signal " + std::to_string(id) + " at station " + std::to_string(s) +
                                  " has no timings (every signal's must be known)");
    }
    // From the earliest arrival on, up to the slots the problem has (one is the departure at the axis' end).
    route::SignalForecast f{id, {}};
    for (const route::GreenWindow& w : it->green) {
      const double end_s = std::min(w.end_s, it->known_until_s);
      if (end_s <= t_s + earliest_s[s] - 1.0 || w.start_s >= end_s) continue;
      if (static_cast<int>(f.green.size()) == dp::kMaxGreenWindows - 1) {
        dropped_windows_ += w.start_s < t_s + g.tf_s() ? 1 : 0;
        continue;
      }
      f.green.push_back({w.start_s, end_s});
    }
    spat.signals.push_back(std::move(f));
  }
  dp::buildHorizonProblem(route_, station, t_s, spat, terminal_, g, settings_, dp::CarState{v_mps, soc, 0.0f},
                          &problem_);
  addTripEndCost(t_s);
}

void TripOracle::addTripEndCost(double t_s) {
  const dp::GridSpec& g = problem_.grid;
  if (options_.arrival_deadline_s >= dp::kNoDeadline_s && options_.reference_arrival_s <= dp::kNoReference_s) return;
  for (int it = 0; it < g.n_t; ++it) {
    const float end_cost = dp::tripEndCost(t_s + g.t(it), options_.arrival_deadline_s, options_.reference_arrival_s,
                                           options_.late_cost_per_s, settings_.gamma);
    for (int pair = 0; pair < g.nVSoc(); ++pair) {
      float& j = problem_.terminal_cost[static_cast<size_t>(pair) * g.n_t + it];
      if (j < dp::kFeasibleLimit) j += end_cost;  // an infeasible SoC stays infeasible
    }
  }
}

double TripOracle::solve(int station, double t_s, float v_mps, float soc,
                         const std::vector<dp::CorridorSignal>& signals) {
  const auto t0 = std::chrono::steady_clock::now();
  buildProblem(station, t_s, v_mps, soc, signals);
  signals_ = signals;
  std::unique_ptr<dp::DpSolver> solver = dp::makeSolver(backend_, problem_.grid, vp_);
  solver->solveInto(problem_, &policy_);  // every layer kept: setTerminal reads any station's
  solved_ = true;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

route::SpatForecast TripOracle::forecastAt(double t_now_s, double horizon_s) const {
  route::SpatForecast spat;
  spat.t_now_s = t_now_s;
  spat.horizon_s = horizon_s;
  for (const dp::CorridorSignal& c : signals_) {
    route::SignalForecast f{c.signal_id, {}};
    for (const route::GreenWindow& w : c.green) {
      const double end_s = std::min(w.end_s, c.known_until_s);
      const bool within = end_s > t_now_s && w.start_s < end_s && w.start_s < t_now_s + horizon_s;
      if (within) f.green.push_back({w.start_s, end_s});
    }
    spat.signals.push_back(std::move(f));
  }
  return spat;
}

void TripOracle::setTerminal(dp::HorizonProblem* h) const {
  if (!solved_) throw std::logic_error("oracle: setTerminal before solve");
  const int k = h->start_station + h->n_steps - problem_.start_station;
  if (k < 0 || k > problem_.n_steps) {
    throw std::invalid_argument("oracle: terminal station " + std::to_string(h->start_station + h->n_steps) +
                                " outside the solved trip");
  }
  const dp::GridSpec& og = problem_.grid;
  const dp::GridSpec& hg = h->grid;
  const float* j = policy_.cost_to_go.data() + static_cast<size_t>(k) * og.nStates();
  // Both axes have the same step: one fraction for every node of the horizon's.
  const double pos = (h->t_start_s - problem_.t_start_s) / og.dt_grid_s;
  const int i0 = static_cast<int>(std::floor(pos));
  const float f = static_cast<float>(pos - i0);
  for (int pair = 0; pair < hg.nVSoc(); ++pair) {
    const float* row = j + static_cast<size_t>(pair) * og.n_t;
    for (int it = 0; it < hg.n_t; ++it) {
      const int a = i0 + it, b = f > 0.0f ? a + 1 : a;  // the node after a is read only with a fraction
      const bool inside = a >= 0 && b < og.n_t;
      h->terminal_cost[static_cast<size_t>(pair) * hg.n_t + it] =
          inside ? dp::tlerp(row[a], row[b], f) : dp::kInfeasibleCost;
    }
  }
}

dp::HorizonTrajectory TripOracle::plan() const {
  if (!solved_) throw std::logic_error("oracle: plan before solve");
  return dp::simulateHorizon(problem_, policy_, vp_, problem_.initial);
}

}  // namespace eco::mpc
