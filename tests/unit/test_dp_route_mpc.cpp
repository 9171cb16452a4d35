// Offline route DP (terminal cost, cache) and the receding-horizon run over a whole route (issue 3).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>

#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/transition.hpp"
#include "mpc/dp_mpc.hpp"
#include "dp_test_fixtures.hpp"
#include "params/vehicle_config.hpp"

namespace eco::dp {
namespace {

TEST(Spat, YellowRuleAndIndicatorSampling) {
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
  // Indicator at 2 s steps from t = 26 s: green at 26, 28 (and 30, 32 with the yellow), red from 34 s, green at 60 s.
  std::uint8_t ind[40];
  route::sampleGreenIndicator(near, 25.0 + 80.0, 26.0, 2.0, 40, ind);
  EXPECT_EQ(ind[0], 1);
  EXPECT_EQ(ind[3], 1);   // 32 s, yellow counted as green
  EXPECT_EQ(ind[4], 0);   // 34 s
  EXPECT_EQ(ind[16], 0);  // 58 s
  EXPECT_EQ(ind[17], 1);  // 60 s
  EXPECT_EQ(ind[39], 0);  // 104 s: beyond the window end (90 s)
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
  EXPECT_LT(v0, kPenalty);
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
  const RouteValue rv =
      loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, std::string(ECO_BINARY_DIR) + "/test-cache");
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
