// Offline route DP (terminal cost, cache) and the receding-horizon run over a whole route.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/transition.hpp"
#include "mpc/dp_mpc.hpp"
#include "dp_test_fixtures.hpp"
#include "params/vehicle_config.hpp"

namespace eco::dp {
namespace {

TEST(Spat, YellowRuleAndRelativeWindows) {
  // Green 0..30 s, yellow 30..33 s, red 33..60 s, cycle 60 s.
  const route::FixedTimeSignal sig{5, 0.0, 30.0, 3.0, 27.0};
  // 20 m from the line at 14 m/s with 3 m/s^2: braking distance 32.7 m > 20 m -> yellow counts as green.
  const route::SignalForecast near = sig.forecast(25.0, 80.0, 20.0, 14.0, 3.0);
  ASSERT_GE(near.green.size(), 2u);
  EXPECT_DOUBLE_EQ(near.green[0].start_s, 25.0);
  EXPECT_DOUBLE_EQ(near.green[0].end_s, 33.0);
  EXPECT_DOUBLE_EQ(near.green[1].start_s, 60.0);
  EXPECT_DOUBLE_EQ(near.green[1].end_s, 90.0) << "a later yellow is red";
  // 100 m away: the car can stop, the yellow is red.
  const route::SignalForecast far = sig.forecast(25.0, 80.0, 100.0, 14.0, 3.0);
  EXPECT_DOUBLE_EQ(far.green[0].end_s, 30.0);
  // Relative to t = 26 s with the forecast ending at 105 s: [0, 7) (the yellow counted), [34, 64) (the 60 s
  // green, clipped to the window end 90 s), unused pairs (0, 0); a slot too few drops the later window.
  float w[2 * kMaxGreenWindows];
  EXPECT_EQ(route::relativeGreenWindows(near, 25.0 + 80.0, 26.0, kMaxGreenWindows, w), 0);
  EXPECT_FLOAT_EQ(w[0], 0.0f);
  EXPECT_FLOAT_EQ(w[1], 7.0f);
  EXPECT_FLOAT_EQ(w[2], 34.0f);
  EXPECT_FLOAT_EQ(w[3], 64.0f);
  EXPECT_EQ(w[4], w[5]);
  EXPECT_TRUE(greenAtTime(w, 6.9f));
  EXPECT_FALSE(greenAtTime(w, 7.0f));
  EXPECT_FLOAT_EQ(departureTime(w, 8.0f), 34.0f);
  EXPECT_FLOAT_EQ(departureTime(w, 40.0f), 40.0f) << "green: leave at once";
  EXPECT_LT(departureTime(w, 64.0f), 0.0f) << "no green left in the forecast";
  EXPECT_EQ(route::relativeGreenWindows(near, 25.0 + 80.0, 26.0, 1, w), 1);
}

// A green still to come is crossed from v_lim / (2 b) after its start (the driver model's red check); a
// green already running, and a window too short for the lead, keep their start.
TEST(Spat, ComingGreensStartAfterTheRedCheckLead) {
  const GridSpec g = coarseGrid();
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  DpSettings plain;
  plain.red_check_decel_mps2 = 0.0f;
  const DpSettings led;
  const RouteValue rv = solveRouteDp(sc.route, g, vehicle(), plain, sc.soc_start);
  int moved = 0, kept_open = 0;
  for (int station : {0, 10, 40, 80, 120}) {
    for (double t_s : {0.0, 17.0, 41.0}) {
      const CarState x{8.0f, sc.soc_start, 0.0f};
      const route::SpatForecast f = forecastFixedTime(sc.route, sc.signals, station, t_s, x.v_mps, g.tf_s(), plain);
      HorizonProblem a, b;
      buildHorizonProblem(sc.route, station, t_s, f, rv, g, plain, x, &a);
      buildHorizonProblem(sc.route, station, t_s, f, rv, g, led, x, &b);
      for (int k = 0; k < a.n_steps; ++k) {
        if (!a.signalWindows(k)) continue;
        const float lead_s = sc.route.v_max_mps[station + k + 1] / (2.0f * led.red_check_decel_mps2);
        ASSERT_GT(lead_s, 0.5f);
        for (int w = 0; w < kMaxGreenWindows; ++w) {
          const float a0 = a.windows(k)[2 * w], a1 = a.windows(k)[2 * w + 1];
          const float b0 = b.windows(k)[2 * w], b1 = b.windows(k)[2 * w + 1];
          if (a0 + lead_s > g.t(g.n_t - 1)) continue;  // past the axis' last node: a departure there
          EXPECT_FLOAT_EQ(b1, a1);
          const bool coming = a0 > 0.0f && a1 - a0 > 2.0f * lead_s;
          EXPECT_FLOAT_EQ(b0, coming ? a0 + lead_s : a0) << "station " << station << " t " << t_s << " window " << w;
          moved += coming ? 1 : 0;
          kept_open += a0 == 0.0f && a1 > 0.0f ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(moved, 5);
  EXPECT_GT(kept_open, 0);
}

TEST(Transition, LerpFeasibleRoundsTheBoundaryToTheNearerNode) {
  EXPECT_FLOAT_EQ(lerpFeasible(10.0f, 20.0f, 0.25f), 12.5f);
  EXPECT_FLOAT_EQ(lerpFeasible(10.0f, kInfeasibleCost, 0.4f), 10.0f);
  EXPECT_EQ(lerpFeasible(10.0f, kInfeasibleCost, 0.6f), kInfeasibleCost);
  EXPECT_FLOAT_EQ(lerpFeasible(kInfeasibleCost, 20.0f, 0.6f), 20.0f);
  EXPECT_EQ(lerpFeasible(kInfeasibleCost, kInfeasibleCost, 0.5f), kInfeasibleCost);
  EXPECT_FLOAT_EQ(lerpFeasible(kPenalty, 0.0f, 0.5f), 0.5f * kPenalty) << "a penalised node is feasible";
}

TEST(Transition, MoveCandidateRunIsMoveCandidateAtEachNode) {
  const GridSpec g = coarseGrid();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> cost(0.0f, 50.0f), unit(0.0f, 1.0f);
  std::vector<float> j(static_cast<size_t>(g.nStates()));
  for (float& x : j) x = unit(rng) < 0.2f ? kInfeasibleCost : cost(rng);  // infeasible nodes among them
  float windows[kGreenWindowFloats];
  for (int w = 0; w < kMaxGreenWindows; ++w) windows[2 * w] = windows[2 * w + 1] = 0.0f;
  windows[0] = 6.0f, windows[1] = 31.0f, windows[2] = 52.0f, windows[3] = 70.0f;
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Transition tr{};
    tr.stage_cost = cost(rng);
    tr.it_shift = static_cast<int>(unit(rng) * 8.0f);
    tr.ft_shift = unit(rng) < 0.3f ? 0.0f : unit(rng);  // whole-node shifts too
    const int iv = static_cast<int>(unit(rng) * (g.n_v - 1)), is = static_cast<int>(unit(rng) * (g.n_soc - 1));
    const CellRows rows = cellRows(g, iv, unit(rng) < 0.3f ? 0.0f : unit(rng), is, unit(rng));
    const float* win = trial % 2 ? windows : nullptr;
    const int n = 1 + trial % kMaxMoveRun;
    for (int it = 0; it + n <= g.n_t; ++it) {
      float f[kMaxMoveRun];
      moveCandidateRun(j.data(), g, tr, rows, it, n, win, f);
      for (int q = 0; q < n; ++q, ++compared) {
        const float one = moveCandidate(j.data(), g, tr, rows, it + q, win);
        ASSERT_EQ(std::memcmp(&f[q], &one, sizeof one), 0)
            << "trial " << trial << " node " << it + q << ": run " << f[q] << ", one node " << one;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(RouteDp, CachedByRouteAndParameters) {
  const GridSpec g = coarseGrid();
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  const DpSettings st;
  const std::string dir = std::string(ECO_BINARY_DIR) + "/test-cache-route-dp";
  const RouteValue a = loadOrSolveRouteDp(sc.route, g, vehicle(), st, sc.soc_start, dir);
  char name[64];
  std::snprintf(name, sizeof(name), "/route_dp_%016llx.bin", static_cast<unsigned long long>(a.key));
  struct stat info;
  ASSERT_EQ(::stat((dir + name).c_str(), &info), 0) << "cache file written";
  const RouteValue b = loadOrSolveRouteDp(sc.route, g, vehicle(), st, sc.soc_start, dir);
  EXPECT_TRUE(a.value == b.value);
  EXPECT_EQ(a.value, solveRouteDp(sc.route, g, vehicle(), st, sc.soc_start).value);
  EXPECT_NE(a.key, routeDpKey(sc.route, g, vehicle(), st, sc.soc_start + 0.01f));
  DpSettings st2 = st;
  st2.gamma = 0.5f;
  EXPECT_NE(a.key, routeDpKey(sc.route, g, vehicle(), st2, sc.soc_start));
}

TEST(RouteDp, ValueIsFiniteFromRestAndNeutralAtTheEnd) {
  const GridSpec g = coarseGrid();
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  const RouteValue rv = solveRouteDp(sc.route, g, vehicle(), DpSettings{}, sc.soc_start);
  // From rest at the start, at the SoC target's node: a finite, plausible cost (fuel g + time s).
  const int is = static_cast<int>(std::lround((sc.soc_start - g.soc0) / g.dsoc));
  const float v0 = rv.at(0)[0 * g.n_soc + is];
  EXPECT_LT(v0, kFeasibleLimit);
  EXPECT_GT(v0, 10.0f);
  // At the end: zero at or above the target, penalised below it.
  const float* end = rv.at(rv.n_stations - 1);
  EXPECT_EQ(end[0 * g.n_soc + g.n_soc - 1], 0.0f);
  EXPECT_GE(end[0 * g.n_soc + 0], kPenalty);
}

TEST(RecedingHorizon, FullRouteRunIsFeasibleAndRespectsSignals) {
  const GridSpec g = coarseGrid();
  const model::VehicleParams& vp = vehicle();
  const BenchScenario sc = makeBenchScenario(g, vp);
  const DpSettings st;
  const RouteValue rv = benchRouteValue(sc, g, st);
  const mpc::RunResult a =
      mpc::runRecedingHorizon(sc.route, sc.signals, g, vp, st, rv, sc.soc_start, Backend::kCpuSerial);
  ASSERT_EQ(static_cast<int>(a.points.size()), sc.route.stations());
  EXPECT_EQ(a.red_violations, 0);
  EXPECT_EQ(a.infeasible_steps, 0);
  EXPECT_GT(a.fuel_g, 0.0);
  EXPECT_LT(a.travel_time_s, 400.0);
  EXPECT_NEAR(a.soc_end, sc.soc_start, 0.05f);
  for (const mpc::RunPoint& q : a.points) {
    EXPECT_LE(q.v_mps, sc.route.v_max_mps[q.station] + 1e-4f) << "station " << q.station;
    if (sc.route.feature[q.station] == route::Feature::kStopSign) {
      EXPECT_EQ(q.v_mps, 0.0f);
    }
  }
  // The same run on cpu-parallel: the same trajectory and fuel.
  const mpc::RunResult b =
      mpc::runRecedingHorizon(sc.route, sc.signals, g, vp, st, rv, sc.soc_start, Backend::kCpuParallel);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].v_mps, b.points[i].v_mps);
    EXPECT_EQ(a.points[i].t_eng_nm, b.points[i].t_eng_nm);
  }
  EXPECT_EQ(a.fuel_g, b.fuel_g);
  std::printf("route run: fuel %.1f g, %.1f s, %d stops, SoC %.3f -> %.3f\n", a.fuel_g, a.travel_time_s, a.stops,
              sc.soc_start, a.soc_end);
}

// The look-ahead DP sees a red beyond the horizon: the terminal cost it sets depends on the arrival time, and
// the full-route run with it still keeps every signal and limit.
TEST(Lookahead, TerminalCostPricesTheSignalsBeyondTheHorizon) {
  const GridSpec g = coarseGrid();
  const model::VehicleParams& vp = vehicle();
  const BenchScenario sc = makeBenchScenario(g, vp);
  const DpSettings st;
  const std::string cache = std::string(ECO_BINARY_DIR) + "/test-cache";
  const RouteValue rv = loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, cache);
  mpc::LookaheadOptions lo;
  lo.n_steps = 40;
  lo.tf_s = g.tf_s() + mpc::Lookahead::kOpenTail_s;
  lo.soc_target = sc.soc_start;
  lo.cache_dir = cache;
  mpc::Lookahead look(sc.route, g, vp, st, Backend::kCpuParallel, lo);
  // Station 0 at t = 0: signal 1 (250 m, 25 stations) lies beyond the 20-station horizon and inside the look-ahead.
  const CarState x{8.0f, sc.soc_start, 0.0f};
  const route::SpatForecast f = forecastFixedTime(sc.route, sc.signals, 0, 0.0, x.v_mps, look.forecast_s(), st);
  HorizonProblem p;
  buildHorizonProblem(sc.route, 0, 0.0, f, rv, g, st, x, &p);
  const std::vector<float> route_only = p.terminal_cost;
  look.setTerminal(0, 0.0, f, x, &p);
  const int iv = static_cast<int>(std::lround(10.0f / g.dv_mps));
  const int is = static_cast<int>(std::lround((sc.soc_start - g.soc0) / g.dsoc));
  float lo_c = kInfeasibleCost, hi_c = 0.0f;
  for (int it = 0; it < g.n_t; ++it) {
    EXPECT_EQ(route_only[g.stateIndex(iv, is, it)], route_only[g.stateIndex(iv, is, 0)]) << "route DP: constant in t";
    const float c = p.terminal_cost[g.stateIndex(iv, is, it)];
    if (c < kFeasibleLimit) {
      lo_c = std::min(lo_c, c);
      hi_c = std::max(hi_c, c);
    }
  }
  EXPECT_GT(hi_c - lo_c, 1.0f) << "arrival time at the horizon's end must matter with a signal ahead";

  const mpc::RunResult a =
      mpc::runRecedingHorizon(sc.route, sc.signals, g, vp, st, rv, sc.soc_start, Backend::kCpuParallel, &lo);
  ASSERT_EQ(static_cast<int>(a.points.size()), sc.route.stations());
  EXPECT_EQ(a.red_violations, 0);
  for (const mpc::RunPoint& q : a.points) EXPECT_LE(q.v_mps, sc.route.v_max_mps[q.station] + 1e-4f);
  std::printf("route run with look-ahead: fuel %.1f g, %.1f s, %d stops, %d infeasible\n", a.fuel_g, a.travel_time_s,
              a.stops, a.infeasible_steps);
}

TEST(RecedingHorizon, StepApiFromOutside) {
  const GridSpec g = coarseGrid();
  const model::VehicleParams& vp = vehicle();
  const BenchScenario sc = makeBenchScenario(g, vp);
  const DpSettings st;
  mpc::DpMpc ctl(sc.route, g, vp, st,
                 loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, std::string(ECO_BINARY_DIR) + "/test-cache"),
                 Backend::kCpuParallel);
  mpc::MpcInput in;
  in.station = 10;
  in.t_s = 12.0;
  in.v_mps = 10.0f;
  in.soc = 0.55f;
  in.spat = forecastFixedTime(sc.route, sc.signals, in.station, in.t_s, in.v_mps, g.tf_s(), st);
  const mpc::MpcOutput out = ctl.step(in);
  EXPECT_EQ(out.status, SolveStatus::kOk);
  EXPECT_TRUE(out.cmd.feasible);
  EXPECT_GT(out.v_target_mps, 0.0f);
  EXPECT_EQ(ctl.lastProblem().start_station, 10);
  // A missing signal in the forecast is an error with context.
  in.spat.signals.clear();
  EXPECT_THROW(ctl.step(in), std::invalid_argument);
}

}  // namespace
}  // namespace eco::dp
