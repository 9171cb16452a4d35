// The corridor DP (dp/corridor_dp.hpp): J(s, v, t) over the whole route with the signals' windows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "dp/corridor_cell.hpp"
#include "dp/corridor_dp.hpp"
#include "dp/corridor_relax.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/time_stencil.hpp"
#include "dp/transition.hpp"
#include "dp_test_fixtures.hpp"
#include "mpc/dp_mpc.hpp"

namespace eco::dp {
namespace {

std::vector<CorridorSignal> windowsOf(const BenchScenario& sc, const DpSettings& st, double span_s) {
  return corridorSignals(forecastFixedTime(sc.route, sc.signals, 0, 0.0, 0.0f, span_s, st));
}

// The corridor DP of the bench corridor with a time axis of the trip plus span_s (solve() not yet called).
CorridorDp benchCorridor(const BenchScenario& sc, const GridSpec& g, float span_s) {
  CorridorOptions o;
  o.span_s = span_s;
  return CorridorDp(sc.route, g, vehicle(), DpSettings{}, o);
}

// The bench corridor (four fixed-time signals, a stop sign) on the coarse grid, which most tests here solve.
class CorridorDpOnBench : public ::testing::Test {
 protected:
  const GridSpec g = coarseGrid();
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  const DpSettings st;
};

// Phase of a fixed-time signal at t: true when green.
bool greenAt(const route::FixedTimeSignal& sig, double t) {
  const double u = std::fmod(std::fmod(t - sig.offset_s, sig.cycle_s()) + sig.cycle_s(), sig.cycle_s());
  return u < sig.green_s;
}

// With every signal green for ever, time does not matter: J(s, v, t) is the signal-free value wherever a car
// can be, to the last bit (the interpolation in t of equal values is exact) unless a stop at a green line
// were cheaper than driving through, which it is not.
TEST_F(CorridorDpOnBench, AlwaysGreenSignalsGiveTheOpenValue) {
  CorridorDp c = benchCorridor(sc, g, 300.0f);
  std::vector<CorridorSignal> green;
  for (const auto& s : sc.signals) green.push_back({s.id, {{0.0, 1e7}}, 1e7});
  c.solve(0, 0.0, green);
  int compared = 0;
  for (int s = 1; s < sc.route.stations(); s += 7) {
    for (float v = 4.0f; v <= sc.route.v_max_mps[s]; v += 2.5f) {
      const float open = c.openValue(s, v);
      if (open >= kFeasibleLimit) continue;
      // From 5 m/s on average (reachable) to the time that still arrives at 4 m/s (inside the axis).
      const double t_late = c.tEnd_s() - sc.route.dd_m * (sc.route.stations() - 1 - s) / 4.0;
      for (double t = 2.0 * s; t < std::min(2.0 * s + 200.0, t_late); t += 17.0) {
        EXPECT_FLOAT_EQ(c.value(s, v, t), open) << "station " << s << " v " << v << " t " << t;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

// The fixed-time signals of the bench corridor: the value depends on the arrival time and is never below the
// signal-free value; the DP's own plan from rest crosses every signal in green (or waits for it) and arrives.
TEST_F(CorridorDpOnBench, SignalsMakeTheValueTimeDependentAndThePlanKeepsThem) {
  CorridorDp c = benchCorridor(sc, g, 400.0f);
  c.solve(0, 0.0, windowsOf(sc, st, 2000.0));
  // 100 m before signal 3 (1000 m) at 12 m/s: the arrival time decides between crossing and a wait.
  const int s = sc.route.stationOf(900.0f);
  float lo = kInfeasibleCost, hi = 0.0f;
  for (double t = 80.0; t < 240.0; t += 1.0) {
    const float j = c.value(s, 12.0f, t);
    ASSERT_LT(j, kFeasibleLimit) << "t " << t;
    EXPECT_GE(j, c.openValue(s, 12.0f) - 1e-3f) << "t " << t;
    lo = std::min(lo, j);
    hi = std::max(hi, j);
  }
  EXPECT_GT(hi - lo, (1.0f - st.gamma) * 10.0f) << "a red ahead must cost at least some of its wait";

  const auto plan = c.plan(0, 0.0f, 0.0);
  ASSERT_EQ(static_cast<int>(plan.size()), sc.route.stations()) << "the plan must reach the route's end";
  for (const auto& p : plan) {
    EXPECT_LE(p.v_mps, sc.route.v_max_mps[p.station] + 1e-4f);
    if (sc.route.feature[p.station] == route::Feature::kStopSign) {
      EXPECT_EQ(p.v_mps, 0.0f);
    }
    if (sc.route.feature[p.station] != route::Feature::kSignal) continue;
    const auto& sig = *std::find_if(sc.signals.begin(), sc.signals.end(),
                                    [&](const route::FixedTimeSignal& f) { return f.id == sc.route.signal_id[p.station]; });
    EXPECT_TRUE(greenAt(sig, p.t_s + p.wait_s)) << "signal " << sig.id << " crossed at " << p.t_s + p.wait_s;
  }
  std::printf("corridor plan: %.1f s to the end, cost %.1f\n", plan.back().t_s, plan.back().cost);
}

// A trip-time budget: a deadline later than any plan's arrival changes nothing (to the bit); one earlier than
// the unhurried plan's arrival makes the plan arrive earlier; the
// lateness is priced at late_cost_per_s a second at the route's end. The hurried plan aims 2 s inside each
// green (green_end_margin_s): at the window's very end, a continuous plan between a node that crosses and one
// that stops at the line can keep neither (measured at a_max 2.5: it ended 10 m before signal 3).
TEST_F(CorridorDpOnBench, ArrivalDeadlineHurriesThePlan) {
  const std::vector<CorridorSignal> sigs = windowsOf(sc, st, 2000.0);
  CorridorOptions o;
  o.span_s = 400.0f;
  o.green_end_margin_s = 2.0f;
  CorridorDp c(sc.route, g, vehicle(), st, o);
  c.solve(0, 0.0, sigs);
  const auto free_plan = c.plan(0, 0.0f, 0.0);
  ASSERT_EQ(static_cast<int>(free_plan.size()), sc.route.stations());
  const int s = sc.route.stationOf(900.0f);
  const float j_free = c.value(s, 12.0f, 150.0);

  c.solve(0, 0.0, sigs, c.tEnd_s() + 10.0);
  EXPECT_EQ(c.value(s, 12.0f, 150.0), j_free);

  const double t_free = free_plan.back().t_s;
  const double deadline = t_free - 10.0;
  c.solve(0, 0.0, sigs, deadline);
  const int last = sc.route.stations() - 1;
  EXPECT_NEAR(c.value(last, 10.0f, deadline + 20.0), CorridorOptions{}.late_cost_per_s * 20.0f, 1e-3f);
  EXPECT_EQ(c.value(last, 10.0f, deadline - 5.0), 0.0f);
  const auto hurried = c.plan(0, 0.0f, 0.0);
  ASSERT_EQ(static_cast<int>(hurried.size()), sc.route.stations());
  EXPECT_LT(hurried.back().t_s, t_free - 3.0) << "the deadline must buy time";
  std::printf("corridor plan: %.1f s free, %.1f s with a deadline at %.1f s\n", t_free, hurried.back().t_s, deadline);
}

// With a deadline every arrival is late and the value at the horizon's end grows with the arrival time
// without bound; an end from which the corridor has no way on (a red it cannot stop for) must still cost more
// than every end with one, or the horizon would aim at it.
TEST_F(CorridorDpOnBench, AnEndWithNoWayOnCostsMoreThanAnyLateEnd) {
  const RouteValue rv = benchRouteValue(sc, g, st);
  CorridorDp c = benchCorridor(sc, g, 400.0f);
  c.solve(0, 0.0, windowsOf(sc, st, 2000.0), 0.0);
  int with_way = 0, without = 0;
  const HorizonProblem first = makeBenchProblems(sc, rv, g, st, 1).front();
  for (int s_sig = 1; s_sig < sc.route.stations(); ++s_sig) {
    if (sc.route.feature[s_sig] != route::Feature::kSignal) continue;
    // A horizon that ends 10 m before the line (too short to stop from speed in a red); its time axis (t_f)
    // spans most of a cycle.
    HorizonProblem h = first;
    h.start_station = s_sig - 1 - h.n_steps;
    h.t_start_s = 2.0 * h.start_station;  // about when a car at 5 m/s on average gets there
    if (h.start_station < 0) continue;
    const std::vector<float> before = h.terminal_cost;
    c.addToTerminal(&h);
    float worst_with_way = 0.0f, least_without = kInfeasibleCost;
    for (int s = 0; s < g.nStates(); ++s) {
      if (!(before[s] < kFeasibleLimit) || !(h.terminal_cost[s] < kFeasibleLimit)) continue;
      const int iv = s / (g.n_soc * g.n_t), it = s % g.n_t;
      const bool way_on = c.value(h.start_station + h.n_steps, g.v(iv), h.t_start_s + g.t(it)) < kFeasibleLimit;
      float& bound = way_on ? worst_with_way : least_without;
      bound = way_on ? std::max(bound, h.terminal_cost[s]) : std::min(bound, h.terminal_cost[s]);
      ++(way_on ? with_way : without);
    }
    EXPECT_GT(least_without, worst_with_way) << "horizon from station " << h.start_station;
  }
  EXPECT_GT(with_way, 0);
  EXPECT_GT(without, 0) << "no end without a way on: the test shows nothing";
}

// In the receding horizon: every horizon's terminal cost gets the corridor DP's time-dependent part, and the
// full-route run keeps every signal and limit.
TEST(CorridorDp, RecedingHorizonRunWithTheCorridorTerminal) {
  const GridSpec g = coarseGrid();
  const model::VehicleParams& vp = vehicle();
  const BenchScenario sc = makeBenchScenario(g, vp);
  const DpSettings st;
  const RouteValue rv = benchRouteValue(sc, g, st);
  CorridorOptions o;
  o.soc_nominal = sc.soc_start;
  const mpc::RunResult a =
      mpc::runRecedingHorizon(sc.route, sc.signals, g, vp, st, rv, sc.soc_start, Backend::kCpuParallel, nullptr, &o);
  ASSERT_EQ(static_cast<int>(a.points.size()), sc.route.stations());
  EXPECT_EQ(a.red_violations, 0);
  for (const mpc::RunPoint& q : a.points) EXPECT_LE(q.v_mps, sc.route.v_max_mps[q.station] + 1e-4f);
  EXPECT_NEAR(a.soc_end, sc.soc_start, 0.05f);
  std::printf("route run with the corridor DP: fuel %.1f g, %.1f s, %d stops, %d infeasible\n", a.fuel_g,
              a.travel_time_s, a.stops, a.infeasible_steps);
}

// The vectorized time row (dp/time_stencil.hpp) against transition.hpp's scalar expression, to the bit: rows
// with infeasible stretches, values just past kFeasibleLimit, every fraction class (0, below, at and above
// one half) and lengths that leave a vector tail.
TEST(CorridorDp, TheVectorTimeRowIsTheScalarRecursionToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> cost(0.0f, 500.0f), frac(0.0f, 1.0f);
  GridSpec g;
  g.n_v = 4;
  g.n_soc = 1;
  g.n_t = 203;
  std::vector<float> j(static_cast<size_t>(g.n_v) * g.n_t);
  for (size_t i = 0; i < j.size(); ++i) {
    const int r = static_cast<int>(rng() % 10);
    j[i] = r == 0 ? kInfeasibleCost : (r == 1 ? kFeasibleLimit * 1.5f : cost(rng));
  }
  for (int i = 200; i < 260; ++i) j[i] = kInfeasibleCost;  // a stretch that no lane may read as feasible
  for (int trial = 0; trial < 400; ++trial) {
    const float fractions[] = {0.0f, 0.25f, 0.5f, 0.75f, frac(rng)};
    const float fv = fractions[trial % 5], ft = fractions[(trial / 5) % 5];
    const int iv = static_cast<int>(rng() % 3), shift = static_cast<int>(rng() % 40);
    const CellRows rows = cellRows(g, iv, fv, 0, 0.0f);
    const int end = g.n_t - shift - (ft > 0.0f ? 1 : 0) - static_cast<int>(rng() % 17);
    std::vector<float> want(g.n_t), got;
    for (float& w : want) w = cost(rng) + (rng() % 4 == 0 ? kInfeasibleCost : 0.0f);
    got = want;
    const float stage = cost(rng);
    for (int it = 0; it < end; ++it) want[it] = std::min(want[it], stage + interpNext(j.data(), rows, it + shift, ft));
    relaxTimeRow(j.data(), rows, shift, ft, stage, end, got.data());
    ASSERT_EQ(0, std::memcmp(want.data(), got.data(), want.size() * sizeof(float)))
        << "trial " << trial << " iv " << iv << " fv " << fv << " shift " << shift << " ft " << ft << " end " << end;
  }
}

// The first window ending after a time (dp/corridor_cell.hpp's bisection, which the CPU's walk along a time row and
// the device's node both use) against the linear walk from the same window: sorted disjoint windows, times on,
// just around and between their ends and starts, every window to start from.
TEST(CorridorDp, TheWindowSearchIsTheLinearWalk) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> gap(0.1, 30.0), length(0.1, 40.0);
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<route::GreenWindow> w;
    double t = gap(rng) - 5.0;
    const int n = 1 + static_cast<int>(rng() % 20);
    for (int i = 0; i < n; ++i) {
      const double start = t + gap(rng);
      w.push_back({start, start + length(rng)});
      t = w.back().end_s;
    }
    std::vector<double> times{-10.0, t + 10.0};
    for (const route::GreenWindow& g : w) {
      for (double x : {g.start_s, g.end_s}) {
        times.insert(times.end(), {x, std::nextafter(x, -1e9), std::nextafter(x, 1e9)});
      }
      times.push_back(0.5 * (g.start_s + g.end_s));
    }
    for (double x : times) {
      for (int from = 0; from <= n; ++from) {
        int walk = from;
        while (walk < n && w[walk].end_s <= x) ++walk;
        ASSERT_EQ(windowEndingAfter(w.data(), n, from, x), walk) << "trial " << trial << " t " << x << " from " << from;
        EXPECT_EQ(windowGreen(w.data(), n, walk, x), walk < n && w[walk].start_s <= x);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

// The table the solve leaves is J at the nodes (value() at a node reads it alone); the CPU backends keep the
// recursion on the CPU's cores.
TEST_F(CorridorDpOnBench, TheTableIsTheValueAtTheNodes) {
  CorridorDp c = benchCorridor(sc, g, 300.0f);
  EXPECT_EQ(c.table(), nullptr);
  const int station = 20;
  c.solve(station, 30.0, windowsOf(sc, st, 2000.0));
  const GridSpec& cg = c.grid();
  ASSERT_EQ(c.tableFloats(), static_cast<size_t>(sc.route.stations() - station) * cg.n_v * cg.n_t);
  int compared = 0;
  for (int s = station; s < sc.route.stations(); s += 13) {
    for (int iv = 0; iv < cg.n_v; iv += 3) {
      for (int it = 0; it < cg.n_t; it += 11) {
        const float j = c.table()[(static_cast<size_t>(s - station) * cg.n_v + iv) * cg.n_t + it];
        EXPECT_EQ(c.value(s, cg.v(iv), 30.0 + cg.t(it)), j) << "station " << s << " iv " << iv << " it " << it;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_EQ(makeCorridorRelax(Backend::kCpuSerial), nullptr);
  EXPECT_EQ(makeCorridorRelax(Backend::kCpuParallel), nullptr);
#if !defined(ECO_HAS_CUDA)
  EXPECT_THROW(makeCorridorRelax(Backend::kCuda), std::runtime_error);
#endif
}

TEST_F(CorridorDpOnBench, RejectsAMissingSignalAndBadOptions) {
  CorridorDp c(sc.route, g, vehicle(), st, CorridorOptions{});
  std::vector<CorridorSignal> sigs = windowsOf(sc, st, 600.0);
  sigs.pop_back();
  EXPECT_THROW(c.solve(0, 0.0, sigs), std::invalid_argument);
  EXPECT_FALSE(c.solved());
  CorridorOptions bad;
  bad.span_s = 0.0f;
  EXPECT_THROW(CorridorDp(sc.route, g, vehicle(), st, bad), std::invalid_argument);
  CorridorOptions bad_late;
  bad_late.late_cost_per_s = -1.0f;
  EXPECT_THROW(CorridorDp(sc.route, g, vehicle(), st, bad_late), std::invalid_argument);
}

}  // namespace
}  // namespace eco::dp
