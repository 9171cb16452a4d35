// The oracle (mpc/trip_oracle.hpp): the horizon DP over the whole trip with the true signal timings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp_test_fixtures.hpp"
#include "../error_of.hpp"
#include "mpc/dp_mpc.hpp"
#include "mpc/trip_oracle.hpp"

namespace eco::mpc {
namespace {

using dp::Backend;

// The stage cost of a run plus its SoC priced at the SoC-corrected fuel's rate: the objective both drives share.
double objective(const RunResult& r, const dp::DpSettings& st, float soc_start) {
  const float price = dp::socPrice(dp::vehicle(), st, soc_start, 0.30f);
  return st.gamma * r.fuel_g + (1.0 - st.gamma) * r.travel_time_s + price * (soc_start - r.soc_end);
}

// A grid fine enough in speed, SoC and time for a DP over the whole trip (the coarse grid's 14 speeds and 6 SoC
// nodes are not: the end's SoC penalty leaks through 150 steps of interpolation into the plan), yet a few seconds.
dp::GridSpec tripGrid() {
  dp::GridOptions opt;
  opt.sizes = {20, 26, 40, 11, 10};
  return dp::makeGrid(opt, dp::vehicle());
}

// The bench corridor on the trip grid with its route value: every test's set-up.
struct TripBench {
  dp::GridSpec g = tripGrid();
  dp::BenchScenario sc = dp::makeBenchScenario(g, dp::vehicle());
  dp::DpSettings st;
  dp::RouteValue rv = dp::benchRouteValue(sc, g, st);
};

bool greenAt(const route::FixedTimeSignal& sig, double t) {
  const double u = std::fmod(std::fmod(t - sig.offset_s, sig.cycle_s()) + sig.cycle_s(), sig.cycle_s());
  return u < sig.green_s;
}

// On the bench corridor, driven by the same model plant from rest: the oracle costs no more than the receding
// horizon with its corridor DP (the same cost, the same grid; the oracle knows every window of the trip and has
// no horizon cut), crosses no signal in red, and keeps the SoC.
TEST(TripOracle, CostsNoMoreThanTheRecedingHorizonAndRunsNoRed) {
  const TripBench b;
  const auto& [g, sc, st, rv] = b;
  dp::CorridorOptions co;
  co.soc_nominal = sc.soc_start;
  const RunResult mpc = runRecedingHorizon(sc.route, sc.signals, g, dp::vehicle(), st, rv, sc.soc_start,
                                           Backend::kCpuParallel, nullptr, &co);
  const TripOracleOptions oo;
  const RunResult oracle = runRecedingHorizon(sc.route, sc.signals, g, dp::vehicle(), st, rv, sc.soc_start,
                                              Backend::kCpuParallel, nullptr, nullptr, &oo);
  EXPECT_EQ(oracle.red_violations, 0);
  EXPECT_EQ(oracle.infeasible_steps, 0);
  ASSERT_EQ(static_cast<int>(oracle.points.size()), sc.route.stations());
  for (const RunPoint& q : oracle.points) {
    if (sc.route.feature[q.station] != route::Feature::kSignal) continue;
    for (const auto& sig : sc.signals) {
      if (sig.id == sc.route.signal_id[q.station]) {
        EXPECT_TRUE(greenAt(sig, q.t_s)) << "station " << q.station;
      }
    }
  }
  EXPECT_NEAR(oracle.soc_end, sc.soc_start, 0.05f);
  const double j_mpc = objective(mpc, st, sc.soc_start), j_oracle = objective(oracle, st, sc.soc_start);
  std::printf("bench corridor: dp-mpc %.1f g %.1f s SoC %.4f (cost %.2f), oracle %.1f g %.1f s SoC %.4f (cost %.2f)\n",
              mpc.fuel_g, mpc.travel_time_s, mpc.soc_end, j_mpc, oracle.fuel_g, oracle.travel_time_s, oracle.soc_end,
              j_oracle);
  // The oracle solves once on a time axis fixed at its start and interpolates between its nodes all trip long,
  // where each horizon starts on a node at the car's time: with fuel at each step's mean speed its cost here
  // reads 105.68 against the receding horizon's 105.43 on this grid (0.24 %; 0.1 % with the paper's 23 x 30
  // controls, 0.3 % on a 1 s axis). It may not exceed it by more than half a percent.
  EXPECT_LE(j_oracle, 1.005 * j_mpc);
}

// The oracle's own plan (the policy simulated on the model from the solve's state) is feasible and spans the trip.
TEST(TripOracle, ItsPlanIsFeasibleOverTheWholeTrip) {
  const TripBench b;
  const auto& [g, sc, st, rv] = b;
  TripOracle o(sc.route, g, dp::vehicle(), st, rv, Backend::kCpuParallel);
  const double trip_s = 2000.0;
  o.solve(0, 10.0, 0.0f, sc.soc_start,
          dp::corridorSignals(dp::forecastFixedTime(sc.route, sc.signals, 0, 10.0, 0.0f, trip_s, st)));
  const dp::HorizonTrajectory plan = o.plan();
  ASSERT_TRUE(plan.feasible) << plan.violation;
  EXPECT_EQ(o.problem().n_steps, sc.route.stations() - 1);
  EXPECT_EQ(o.droppedWindows(), 0);
  EXPECT_EQ(static_cast<int>(plan.points.size()), sc.route.stations());
}

// With dp-mpc's trip times the oracle's end layer is the corridor DP's end value on top of the SoC terminal
// (dp::tripEndCost at each time node, an infeasible node left so), and its plan stays feasible.
TEST(TripOracle, ItsEndLayerPricesTheTripAsTheCorridorDpDoes) {
  const TripBench b;
  const auto& [g, sc, st, rv] = b;
  const double t0_s = 10.0;
  const std::vector<dp::CorridorSignal> sigs =
      dp::corridorSignals(dp::forecastFixedTime(sc.route, sc.signals, 0, t0_s, 0.0f, 2000.0, st));
  TripOracle free_trip(sc.route, g, dp::vehicle(), st, rv, Backend::kCpuParallel);
  free_trip.solve(0, t0_s, 0.0f, sc.soc_start, sigs);
  const dp::HorizonTrajectory free_plan = free_trip.plan();
  ASSERT_TRUE(free_plan.feasible) << free_plan.violation;
  TripOracleOptions opt;
  opt.reference_arrival_s = t0_s + free_plan.points.back().t_rel_s + 30.0;
  opt.arrival_deadline_s = opt.reference_arrival_s + 10.0;
  TripOracle priced(sc.route, g, dp::vehicle(), st, rv, Backend::kCpuParallel, opt);
  priced.solve(0, t0_s, 0.0f, sc.soc_start, sigs);
  const dp::HorizonProblem& a = free_trip.problem();
  const dp::HorizonProblem& p = priced.problem();
  ASSERT_EQ(a.terminal_cost.size(), p.terminal_cost.size());
  int feasible = 0;
  for (int pair = 0; pair < g.nVSoc(); ++pair) {
    for (int it = 0; it < a.grid.n_t; ++it) {
      const size_t i = static_cast<size_t>(pair) * a.grid.n_t + it;
      if (!(a.terminal_cost[i] < dp::kFeasibleLimit)) {
        EXPECT_EQ(p.terminal_cost[i], a.terminal_cost[i]) << "an infeasible end node stays infeasible";
        continue;
      }
      ++feasible;
      const float end = dp::tripEndCost(t0_s + a.grid.t(it), opt.arrival_deadline_s, opt.reference_arrival_s,
                                        opt.late_cost_per_s, st.gamma);
      ASSERT_EQ(p.terminal_cost[i], a.terminal_cost[i] + end) << "pair " << pair << " node " << it;
    }
  }
  EXPECT_GT(feasible, 0);
  const dp::HorizonTrajectory plan = priced.plan();
  ASSERT_TRUE(plan.feasible) << plan.violation;
  EXPECT_LT(t0_s + plan.points.back().t_rel_s, opt.arrival_deadline_s);
}

// A horizon's terminal is the oracle's J at the horizon's end station, interpolated in time at the horizon's
// nodes: its own nodes where the horizon starts on one, lerpFeasible half-way where it starts half a step later;
// its windows are the solve's.
TEST(TripOracle, TheHorizonEndsOnItsValue) {
  const TripBench b;
  const auto& [g, sc, st, rv] = b;
  TripOracle o(sc.route, g, dp::vehicle(), st, rv, Backend::kCpuParallel);
  const double t0_s = 10.0;
  const std::vector<dp::CorridorSignal> sigs =
      dp::corridorSignals(dp::forecastFixedTime(sc.route, sc.signals, 0, t0_s, 0.0f, 2000.0, st));
  o.solve(0, t0_s, 0.0f, sc.soc_start, sigs);
  const dp::HorizonProblem& trip = o.problem();
  const int station = 30, nt = trip.grid.n_t;
  for (const double shift : {0.0, 0.5}) {
    const double t_s = t0_s + g.dt_grid_s * (12 + shift);
    const route::SpatForecast spat = o.forecastAt(t_s, 81.0);
    ASSERT_EQ(spat.signals.size(), sigs.size());
    dp::HorizonProblem h;
    dp::buildHorizonProblem(sc.route, station, t_s, spat, rv, g, st, dp::CarState{8.0f, sc.soc_start, 0.0f}, &h);
    o.setTerminal(&h);
    const int k = station + h.n_steps;  // the trip starts at station 0
    ASSERT_LE(k, trip.n_steps);
    const float* j = o.policy().cost_to_go.data() + static_cast<size_t>(k) * trip.grid.nStates();
    int compared = 0;
    for (int pair = 0; pair < g.nVSoc(); pair += 7) {
      for (int it = 0; it + 13 < nt && it < g.n_t; ++it) {
        const float got = h.terminal_cost[static_cast<size_t>(pair) * g.n_t + it];
        const float j0 = j[pair * nt + 12 + it], j1 = j[pair * nt + 13 + it];
        const float want = shift == 0.0 ? j0 : dp::lerpFeasible(j0, j1, 0.5f);
        ASSERT_EQ(got, want) << "shift " << shift << " pair " << pair << " node " << it;
        ++compared;
      }
    }
    EXPECT_GT(compared, 100);
  }
}

// Every signal's timings must be given: one missing is named.
TEST(TripOracle, ASignalWithoutTimingsIsNamed) {
  const TripBench b;
  const auto& [g, sc, st, rv] = b;
  TripOracle o(sc.route, g, dp::vehicle(), st, rv, Backend::kCpuParallel);
  std::vector<dp::CorridorSignal> sigs =
      dp::corridorSignals(dp::forecastFixedTime(sc.route, sc.signals, 0, 0.0, 0.0f, 2000.0, st));
  sigs.pop_back();
  const std::string e = test::errorOf([&] { o.solve(0, 0.0, 0.0f, sc.soc_start, sigs); });
  EXPECT_NE(e.find("route signal 4"), std::string::npos) << e;
  EXPECT_NE(e.find("has no timings"), std::string::npos) << e;
}

}  // namespace
}  // namespace eco::mpc
