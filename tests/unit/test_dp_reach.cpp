// Reachable-only solves (dp/reach.hpp): a solver whose caller keeps no tables solves only the nodes the
// measured state can reach. Its first command, status and forward simulation, and the cost-to-go and controls
// inside the boxes, must be those of the whole grid to the bit, on both CPU backends; and the boxes must
// leave out what the car cannot reach. The transition tables kept from solve to solve (dp/table_slots.hpp)
// build the rows of the boxes they lack.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "dp/dp_solver.hpp"
#include "dp/policy_use.hpp"
#include "dp/problem_builder.hpp"
#include "dp/reach.hpp"
#include "dp/table_slots.hpp"
#include "dp_test_fixtures.hpp"

namespace eco::dp {
namespace {

// The grid of the threaded equivalence test: the paper's 2 s time step (40 nodes over 80 s), fewer nodes
// elsewhere so that cpu-serial stays fast.
GridSpec twoSecondGrid() {
  GridOptions opt;
  opt.sizes = {24, 10, 40, 20, 12};
  return makeGrid(opt, vehicle());
}

// The bench sequence plus random states, stations and times on the bench corridor (four signals, a stop sign).
std::vector<HorizonProblem> problemsOn(const GridSpec& g, int n_bench, int n_random) {
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  const DpSettings st;
  const RouteValue rv = benchRouteValue(sc, g, st);
  std::vector<HorizonProblem> out = makeBenchProblems(sc, rv, g, st, n_bench);
  std::mt19937 rng(5);
  for (int i = 0; i < n_random; ++i) out.push_back(randomBenchProblem(sc, rv, g, st, &rng));
  return out;
}

void expectReachableOnlyEqualsWholeGrid(Backend backend, const GridSpec& g, const std::vector<HorizonProblem>& problems) {
  const model::VehicleParams& vp = vehicle();
  auto whole = makeSolver(backend, g, vp);
  auto lean = makeSolver(backend, g, vp);
  lean->setKeepTables(false);
  std::vector<ReachBox> boxes;
  double solved = 0, all = 0;
  int feasible = 0;
  for (const HorizonProblem& p : problems) {
    const Policy a = whole->solve(p);
    const Policy b = lean->solve(p);
    const std::string where = std::string(toString(backend)) + " station " + std::to_string(p.start_station) +
                              " v " + std::to_string(p.initial.v_mps);
    ASSERT_EQ(a.status, b.status) << where;
    EXPECT_EQ(a.violation, b.violation) << where;
    EXPECT_EQ(a.first_command.control, b.first_command.control) << where;
    EXPECT_EQ(a.first_command.expected_cost, b.first_command.expected_cost) << where;
    feasible += a.feasible;
    const HorizonTrajectory ta = simulateHorizon(p, a, vp, p.initial);
    const HorizonTrajectory tb = simulateHorizon(p, b, vp, p.initial);
    ASSERT_EQ(ta.points.size(), tb.points.size()) << where;
    for (size_t k = 0; k < ta.points.size(); ++k) {
      EXPECT_EQ(ta.points[k].cmd.control, tb.points[k].cmd.control) << where << " k " << k;
      EXPECT_EQ(ta.points[k].t_rel_s, tb.points[k].t_rel_s) << where << " k " << k;
    }
    reachBoxes(p, vehicle(), true, &boxes);
    for (int k = 0; k < p.n_steps; ++k) {
      const ReachBox& box = boxes[k];
      for (int iv = 0; iv < g.n_v; ++iv) {
        for (int isoc = 0; isoc < g.n_soc; ++isoc) {
          for (int it = 0; it < g.n_t; ++it) {
            const int s = g.stateIndex(iv, isoc, it);
            all += 1;
            if (box.contains(iv, isoc, it)) {
              solved += 1;
              ASSERT_EQ(a.costAt(k)[s], b.costAt(k)[s]) << where << " k " << k << " node " << iv << "," << isoc
                                                        << "," << it;
              ASSERT_EQ(a.controlsAt(k)[s], b.controlsAt(k)[s]) << where << " k " << k;
            } else {
              ASSERT_EQ(b.costAt(k)[s], kInfeasibleCost) << where << " k " << k;
            }
          }
        }
      }
    }
  }
  EXPECT_GE(feasible, static_cast<int>(problems.size()) / 2) << "most horizons should be feasible";
  EXPECT_LT(solved, 0.7 * all) << "the boxes should leave out much of the grid";
  std::printf("%s: %zu problems (%d feasible), %.1f %% of the nodes solved\n", toString(backend), problems.size(),
              feasible, 100.0 * solved / all);
}

TEST(DpReach, SerialSolvesTheBoxesAsTheWholeGridDoes) {
  const GridSpec g = twoSecondGrid();
  expectReachableOnlyEqualsWholeGrid(Backend::kCpuSerial, g, problemsOn(g, 6, 10));
}

TEST(DpReach, ParallelSolvesTheBoxesAsTheWholeGridDoes) {
  const GridSpec g = twoSecondGrid();
  expectReachableOnlyEqualsWholeGrid(Backend::kCpuParallel, g, problemsOn(g, 30, 60));
}

TEST(DpReach, CoarseGridToo) {
  const GridSpec g = coarseGrid();
  expectReachableOnlyEqualsWholeGrid(Backend::kCpuParallel, g, problemsOn(g, 20, 40));
}

// A free road at 15 m/s: one step later the car is within a node or two of 15 m/s and under a second on,
// and the latest time grows by at most the slowest step's (the 4 m/s floor: 2.5 s) per step.
TEST(DpReach, BoxesFollowTheKinematics) {
  const GridSpec g = twoSecondGrid();
  HorizonProblem p;
  p.grid = g;
  p.n_steps = g.n_steps;
  p.v_max_mps.assign(p.n_steps + 1, 20.0f);
  p.v_min_mps.assign(p.n_steps + 1, 4.0f);
  p.grade_rad.assign(p.n_steps, 0.0f);
  p.end_feature.assign(p.n_steps, kEndNone);
  p.green_windows.assign(static_cast<size_t>(p.n_steps) * kGreenWindowFloats, 0.0f);
  p.terminal_cost.assign(g.nStates(), 0.0f);
  p.initial = CarState{15.0f, 0.55f, 0.0f};
  std::vector<ReachBox> boxes;
  reachBoxes(p, vehicle(), true, &boxes);
  ASSERT_EQ(boxes.size(), static_cast<size_t>(p.n_steps));
  const float v1_hi = std::sqrt(15.0f * 15.0f + 2.0f * p.accel_max_mps2 * g.dd_m);
  EXPECT_LE(g.v(boxes[1].iv_hi), v1_hi + 2.0f * g.dv_mps);
  EXPECT_GE(g.v(boxes[1].iv_lo), std::sqrt(15.0f * 15.0f + 2.0f * p.accel_min_mps2 * g.dd_m) - 2.0f * g.dv_mps);
  EXPECT_LE(boxes[1].it_hi, 2);
  EXPECT_LE(boxes[1].is_hi - boxes[1].is_lo, 3) << "a step of under a second moves the SoC by a fraction of a node";
  for (int k = 1; k < p.n_steps; ++k) {
    EXPECT_GE(boxes[k].iv_lo, static_cast<int>(4.0f / g.dv_mps) - 1) << "the 4 m/s floor, k " << k;
    EXPECT_LE(boxes[k].it_hi, boxes[k - 1].it_hi + 3) << "k " << k;  // 2.5 s / 2 s, rounded out
  }
  EXPECT_LT(boxes.back().it_hi, g.n_t - 1) << "a 200 m horizon at >= 4 m/s ends before t_f";
  std::vector<ReachBox> whole;
  reachBoxes(p, vehicle(), false, &whole);
  for (const ReachBox& b : whole) {
    EXPECT_EQ(b.iv_lo, 0);
    EXPECT_EQ(b.iv_hi, g.n_v - 1);
    EXPECT_EQ(b.is_lo, 0);
    EXPECT_EQ(b.is_hi, g.n_soc - 1);
    EXPECT_EQ(b.it_lo, 0);
    EXPECT_EQ(b.it_hi, g.n_t - 1);
  }

  // A signal at position 10, red until 60 s: the car may stand there, and the boxes beyond reach its departure.
  p.end_feature[9] = kEndSignal;
  p.v_min_mps[10] = 0.0f;
  float* w = p.green_windows.data() + 9 * kGreenWindowFloats;
  w[0] = 60.0f;
  w[1] = 200.0f;
  reachBoxes(p, vehicle(), true, &boxes);
  EXPECT_EQ(boxes[10].iv_lo, 0) << "standing at the line";
  EXPECT_GE(g.t(boxes[10].it_hi), 60.0f) << "the departure at the green's start";
}

}  // namespace

namespace {

StepLimits limitsOfGrade(float grade_rad) {
  return makeStepLimits(grade_rad, 0.0f, 14.0f, kEndNone, 0.5f, -2.5f, 2.5f, kSnapFraction);
}

ReachBox speeds(int iv_lo, int iv_hi) { return ReachBox{iv_lo, iv_hi, 0, 0, 0, 0}; }

int rowsToBuild(const std::vector<std::uint8_t>& build) { return static_cast<int>(std::count(build.begin(), build.end(), 1)); }

}  // namespace

TEST(TableSlots, KnownLimitsBuildOnlyTheRowsTheirTableLacks) {
  TableSlots slots(4, 10);
  std::vector<std::uint8_t> build(10);
  slots.begin();
  const int a = slots.assign(limitsOfGrade(0.01f), speeds(2, 5), build.data());
  EXPECT_EQ(rowsToBuild(build), 4);
  EXPECT_EQ(build[1], 0);
  EXPECT_EQ(build[2], 1);
  EXPECT_EQ(slots.assign(limitsOfGrade(0.01f), speeds(4, 6), build.data()), a) << "the same limits in one call";
  EXPECT_EQ(rowsToBuild(build), 1) << "row 6 alone";
  EXPECT_EQ(build[6], 1);
  slots.begin();
  EXPECT_EQ(slots.assign(limitsOfGrade(0.01f), speeds(2, 6), build.data()), a) << "kept by the next call";
  EXPECT_EQ(rowsToBuild(build), 0);
  EXPECT_NE(slots.assign(limitsOfGrade(0.02f), speeds(2, 6), build.data()), a) << "other limits, another table";
  EXPECT_EQ(rowsToBuild(build), 5);
}

TEST(TableSlots, NewLimitsTakeTheLeastRecentlyUsedTableOfAnEarlierCall) {
  TableSlots slots(2, 4);
  std::vector<std::uint8_t> build(4);
  slots.begin();
  const int first = slots.assign(limitsOfGrade(0.01f), speeds(0, 3), build.data());
  slots.begin();
  const int second = slots.assign(limitsOfGrade(0.02f), speeds(0, 3), build.data());
  slots.begin();
  EXPECT_EQ(slots.assign(limitsOfGrade(0.02f), speeds(0, 3), build.data()), second);
  EXPECT_EQ(slots.assign(limitsOfGrade(0.03f), speeds(0, 3), build.data()), first) << "the older table goes";
  EXPECT_EQ(rowsToBuild(build), 4) << "and is built anew";
  EXPECT_THROW(slots.assign(limitsOfGrade(0.04f), speeds(0, 3), build.data()), std::length_error)
      << "both tables are this call's";
}

}  // namespace eco::dp
