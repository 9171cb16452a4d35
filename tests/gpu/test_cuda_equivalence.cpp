// The CUDA backend against cpu-serial (the reference) and cpu-parallel: the same argmin control on
// >= 99.9 % of feasible cells and cost-to-go within 1e-5 relative where both are feasible, on random
// horizon problems, on the bench sequence, in batches, and over a full-route receding-horizon run. The
// forward simulation on the device (status, first command, violation) must equal the host's finishPolicy
// on the same tables exactly, and cpu-serial's on the bench sequence; with the tables off (the MPC's use)
// the summary and the one J layer kept must be those of the full tables.
// Skips (with the reason) where no CUDA device is usable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dp/cuda_hook.hpp"
#include "dp/dp_solver.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/solver_common.hpp"
#include "dp/transition.hpp"
#include "mpc/dp_mpc.hpp"
#include "params/vehicle_config.hpp"

namespace eco {
namespace {

struct Agreement {
  long feasible_cells = 0;   // cells with a control in the reference
  long same_control = 0;     // ... where the CUDA control equals the reference's
  long feasibility_mismatch = 0;
  long bitwise_equal_cost = 0;
  double max_rel_cost_diff = 0.0;

  void add(const dp::Policy& ref, const dp::Policy& got) {
    ASSERT_EQ(ref.cost_to_go.size(), got.cost_to_go.size());
    ASSERT_EQ(ref.control.size(), got.control.size());
    for (size_t s = 0; s < ref.control.size(); ++s) {
      const bool fr = ref.control[s] != dp::kNoControl;
      const bool fg = got.control[s] != dp::kNoControl;
      if (fr != fg) ++feasibility_mismatch;
      if (!fr) continue;
      ++feasible_cells;
      if (ref.control[s] == got.control[s]) ++same_control;
    }
    for (size_t s = 0; s < ref.cost_to_go.size(); ++s) {
      const float a = ref.cost_to_go[s], b = got.cost_to_go[s];
      if (a == b) ++bitwise_equal_cost;
      if (a >= dp::kFeasibleLimit || b >= dp::kFeasibleLimit) continue;  // infeasible cell (transition.hpp)
      const double rel = std::fabs(static_cast<double>(a) - b) / std::max(1e-6, std::fabs(static_cast<double>(a)));
      max_rel_cost_diff = std::max(max_rel_cost_diff, rel);
    }
  }

  void expectAgreement(const std::string& what, size_t n_costs) const {
    const double share = feasible_cells ? static_cast<double>(same_control) / feasible_cells : 1.0;
    std::printf("%s: %ld feasible cells, same control %.6f, feasibility mismatches %ld, max rel cost diff %.3g, "
                "bitwise-equal cost-to-go %ld of %zu\n",
                what.c_str(), feasible_cells, share, feasibility_mismatch, max_rel_cost_diff, bitwise_equal_cost,
                n_costs);
    EXPECT_GT(feasible_cells, 0) << what << ": no feasible cell, the comparison would be empty";
    EXPECT_GE(share, 0.999) << what;
    EXPECT_LE(max_rel_cost_diff, 1e-5) << what;
    EXPECT_LE(feasibility_mismatch, feasible_cells / 1000) << what;
  }
};

// The fields finishPolicy sets. Status, violation and command always exactly; the expected cost exactly
// where the tables are bitwise equal (the bench sequence), else within 1e-5 relative: on the random
// problems a few cost-to-go values differ in their last bits between nvcc and g++ (docs/BENCHMARKS.md).
void expectSameSummary(const dp::Policy& ref, const dp::Policy& got, const std::string& what, bool exact_cost = true) {
  EXPECT_EQ(ref.status, got.status) << what;
  EXPECT_EQ(ref.feasible, got.feasible) << what;
  EXPECT_EQ(ref.violation, got.violation) << what;
  EXPECT_EQ(ref.first_command.feasible, got.first_command.feasible) << what;
  EXPECT_EQ(ref.first_command.control, got.first_command.control) << what;
  EXPECT_EQ(ref.first_command.t_eng_nm, got.first_command.t_eng_nm) << what;
  EXPECT_EQ(ref.first_command.t_bsg_nm, got.first_command.t_bsg_nm) << what;
  EXPECT_EQ(ref.initial_cost, got.first_command.expected_cost) << what;
  if (exact_cost) {
    EXPECT_EQ(ref.initial_cost, got.initial_cost) << what;
  } else {
    EXPECT_NEAR(ref.initial_cost, got.initial_cost, 1e-5f * std::max(1.0f, std::fabs(ref.initial_cost))) << what;
  }
}

// The host's finishPolicy on the tables the CUDA backend downloaded must give what its forward kernel gave.
void expectDeviceForwardEqualsHost(const dp::HorizonProblem& p, const model::VehicleParams& vp, const dp::Policy& got,
                                   const std::string& what, bool exact_cost = true) {
  dp::Policy host = got;
  dp::finishPolicy(p, vp, &host);
  expectSameSummary(host, got, what + " (device forward simulation vs host on the same tables)", exact_cost);
}

// Cuts a problem to its first n steps, as a horizon near the route's end (the terminal cost is kept as it is).
void shortenHorizon(dp::HorizonProblem* p, int n) {
  p->n_steps = n;
  p->v_max_mps.resize(n + 1);
  p->v_min_mps.resize(n + 1);
  p->grade_rad.resize(n);
  p->end_feature.resize(n);
  p->green_windows.resize(static_cast<size_t>(n) * dp::kGreenWindowFloats);
}

class CudaEquivalence : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!gpu::cudaDeviceAvailable(&why)) GTEST_SKIP() << "no CUDA device: " << why;
    vp_ = params::loadVehicle(params::defaultVehicleIni());
  }

  dp::GridSpec grid(dp::GridSizes sizes) const {
    dp::GridOptions opt;
    opt.sizes = sizes;
    return dp::makeGrid(opt, vp_);
  }

  // A random horizon: speed limits, grades, a signal with a random red interval (green windows [0, red_from)
  // and [red_from + red_len, beyond t_f)) and a stop sign at random positions, a random initial state;
  // terminal cost from the bench route's DP (shape of a real one) plus a random price of the arrival time
  // (the look-ahead DP's terminal depends on t), infeasible nodes kept infeasible.
  dp::HorizonProblem randomProblem(const dp::GridSpec& g, const dp::RouteValue& terminal, std::mt19937* rng) const {
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    dp::HorizonProblem p;
    p.grid = g;
    p.n_steps = g.n_steps;
    p.v_max_mps.assign(p.n_steps + 1, 8.0f + 8.0f * u01(*rng));
    p.v_min_mps.assign(p.n_steps + 1, 0.0f);
    p.grade_rad.resize(p.n_steps);
    for (auto& gr : p.grade_rad) gr = 0.06f * (u01(*rng) - 0.5f);
    p.end_feature.assign(p.n_steps, dp::kEndNone);
    p.green_windows.assign(static_cast<size_t>(p.n_steps) * dp::kGreenWindowFloats, 0.0f);
    const int k_signal = static_cast<int>(u01(*rng) * (p.n_steps - 1));
    p.end_feature[k_signal] = dp::kEndSignal;
    const float red_from = u01(*rng) * g.tf_s(), red_len = 2.0f + u01(*rng) * 0.5f * g.tf_s();
    float* w = p.green_windows.data() + static_cast<size_t>(k_signal) * dp::kGreenWindowFloats;
    w[0] = 0.0f;
    w[1] = red_from;
    w[2] = red_from + red_len;
    w[3] = 2.0f * g.tf_s();
    if (u01(*rng) < 0.5f) {
      const int k_stop = static_cast<int>(u01(*rng) * (p.n_steps - 1));
      if (k_stop != k_signal) p.end_feature[k_stop] = dp::kEndStopSign;
    }
    const int station = static_cast<int>(u01(*rng) * (terminal.n_stations - 1));
    const float* route_value = terminal.at(station);
    const float t_pref = u01(*rng) * g.tf_s(), price = 0.05f * u01(*rng);
    p.terminal_cost.resize(g.nStates());
    for (int vs = 0; vs < g.nVSoc(); ++vs) {
      for (int it = 0; it < g.n_t; ++it) {
        const float c = route_value[vs];
        p.terminal_cost[static_cast<size_t>(vs) * g.n_t + it] =
            c >= dp::kFeasibleLimit ? c : c + price * std::fabs(g.t(it) - t_pref);
      }
    }
    p.initial.v_mps = u01(*rng) * p.v_max_mps[0];
    p.initial.soc = g.soc0 + u01(*rng) * (g.socMax() - g.soc0);
    p.initial.t_rel_s = 0.0f;
    return p;
  }

  model::VehicleParams vp_{};
};

TEST_F(CudaEquivalence, RandomProblemsMatchCpuSerial) {
  const dp::GridSpec g = grid(dp::GridSizes{20, 12, 24, 12, 12});
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  auto serial = dp::makeSolver(dp::Backend::kCpuSerial, g, vp_);
  auto cuda = dp::makeSolver(dp::Backend::kCuda, g, vp_);
  // The default a_max and the narrower reach of 1.5 m/s^2 (fewer nodes in each step's box).
  for (const float a_max : {static_cast<float>(dp::kDefaultAccelMax_mps2), 1.5f}) {
    const std::string at = " at a_max " + std::to_string(a_max).substr(0, 3);
    std::mt19937 rng(20261213);
    Agreement agree;
    size_t n_costs = 0;
    dp::Policy ref, got;
    for (int i = 0; i < 120; ++i) {
      dp::HorizonProblem p = randomProblem(g, terminal, &rng);
      p.accel_max_mps2 = a_max;
      serial->solveInto(p, &ref);
      cuda->solveInto(p, &got);
      agree.add(ref, got);
      n_costs += ref.cost_to_go.size();
      expectSameSummary(ref, got, "problem " + std::to_string(i) + at + " (cuda vs cpu-serial)", false);
      expectDeviceForwardEqualsHost(p, vp_, got, "problem " + std::to_string(i) + at, false);
    }
    agree.expectAgreement("120 random problems" + at + " vs cpu-serial", n_costs);
  }
}

TEST_F(CudaEquivalence, BenchSequenceOnPaperGridMatchesCpuSerial) {
  const dp::GridSpec g = grid(dp::kPaperSizes);
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  const auto problems = dp::makeBenchProblems(sc, terminal, g, settings, 50);
  auto serial = dp::makeSolver(dp::Backend::kCpuSerial, g, vp_);
  auto cuda = dp::makeSolver(dp::Backend::kCuda, g, vp_);
  Agreement agree;
  size_t n_costs = 0;
  dp::Policy ref, got;
  for (size_t i = 0; i < problems.size(); ++i) {
    const dp::HorizonProblem& p = problems[i];
    serial->solveInto(p, &ref);
    cuda->solveInto(p, &got);
    agree.add(ref, got);
    n_costs += ref.cost_to_go.size();
    expectSameSummary(ref, got, "bench problem " + std::to_string(i) + " (cuda vs cpu-serial)");
    expectDeviceForwardEqualsHost(p, vp_, got, "bench problem " + std::to_string(i));
  }
  agree.expectAgreement("bench sequence (paper grid) vs cpu-serial", n_costs);
}

TEST_F(CudaEquivalence, BatchEqualsOneByOne) {
  const dp::GridSpec g = grid(dp::kPaperSizes);
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  auto problems = dp::makeBenchProblems(sc, terminal, g, settings, 12);
  // A shorter horizon in the batch (as at a route's end): each problem keeps its own step count.
  shortenHorizon(&problems.back(), 7);
  auto cuda = dp::makeSolver(dp::Backend::kCuda, g, vp_);
  std::vector<dp::Policy> batch;
  cuda->solveBatch(problems, &batch);
  ASSERT_EQ(batch.size(), problems.size());
  dp::Policy single;
  for (size_t i = 0; i < problems.size(); ++i) {
    cuda->solveInto(problems[i], &single);
    EXPECT_EQ(single.cost_to_go, batch[i].cost_to_go) << "problem " << i;
    EXPECT_EQ(single.control, batch[i].control) << "problem " << i;
    expectSameSummary(single, batch[i], "batch problem " + std::to_string(i));
  }
}

// Tables off (the MPC's use): the same status, first command and violation as with full tables, the one J
// layer asked for bit for bit (clipped to a shorter horizon's last position; layer 0, which only the tables
// or this layer need, too), and nothing else held; in a batch too, and full tables again once switched back.
TEST_F(CudaEquivalence, TablesOffKeepsSummaryAndOneLayer) {
  const dp::GridSpec g = grid(dp::kPaperSizes);
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  auto problems = dp::makeBenchProblems(sc, terminal, g, settings, 8);
  shortenHorizon(&problems.back(), 7);  // shorter than the layer asked for below
  auto full = dp::makeSolver(dp::Backend::kCuda, g, vp_);
  auto lean = dp::makeSolver(dp::Backend::kCuda, g, vp_);
  lean->setKeepTables(false);
  EXPECT_THROW(lean->setHostLayer(-2), std::invalid_argument);
  const int layer = 12;
  std::vector<dp::Policy> ref(problems.size());
  for (size_t i = 0; i < problems.size(); ++i) full->solveInto(problems[i], &ref[i]);
  dp::Policy got;
  for (int asked : {-1, 0, layer}) {
    lean->setHostLayer(asked);
    for (size_t i = 0; i < problems.size(); ++i) {
      const std::string what = "problem " + std::to_string(i) + ", layer " + std::to_string(asked);
      lean->solveInto(problems[i], &got);
      expectSameSummary(ref[i], got, what);
      EXPECT_FALSE(got.full_tables) << what;
      EXPECT_THROW(got.controlsAt(0), std::out_of_range) << what;
      const int kept = asked < 0 ? -1 : std::min(asked, problems[i].n_steps);
      EXPECT_EQ(got.cost_layer, kept) << what;
      if (kept < 0) {
        EXPECT_THROW(got.costAt(0), std::out_of_range) << what;
        continue;
      }
      const float* a = ref[i].costAt(kept);
      EXPECT_TRUE(std::equal(a, a + g.nStates(), got.costAt(kept))) << what;
      EXPECT_THROW(got.costAt(kept == 0 ? 1 : 0), std::out_of_range) << what;
    }
  }
  std::vector<dp::Policy> batch;
  lean->solveBatch(problems, &batch);
  for (size_t i = 0; i < problems.size(); ++i) {
    const std::string what = "batch problem " + std::to_string(i);
    expectSameSummary(ref[i], batch[i], what);
    const int kept = std::min(layer, problems[i].n_steps);
    ASSERT_EQ(batch[i].cost_layer, kept) << what;
    const float* a = ref[i].costAt(kept);
    EXPECT_TRUE(std::equal(a, a + g.nStates(), batch[i].costAt(kept))) << what;
  }
  // A single solve once the buffers hold a batch (the downloaded ranges depend on the batch, not capacity).
  lean->solveInto(problems[1], &got);
  expectSameSummary(ref[1], got, "single solve after the batch");
  EXPECT_TRUE(std::equal(ref[1].costAt(layer), ref[1].costAt(layer) + g.nStates(), got.costAt(layer)));
  lean->setKeepTables(true);
  lean->solveInto(problems.front(), &got);
  EXPECT_TRUE(got.full_tables);
  EXPECT_EQ(got.cost_to_go, ref.front().cost_to_go);
  EXPECT_EQ(got.control, ref.front().control);
}

TEST_F(CudaEquivalence, FullRouteRecedingHorizonMatchesCpu) {
  const dp::GridSpec g = grid(dp::kPaperSizes);
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  const mpc::RunResult cpu = mpc::runRecedingHorizon(sc.route, sc.signals, g, vp_, settings, terminal, sc.soc_start,
                                                     dp::Backend::kCpuParallel);
  const mpc::RunResult gpu = mpc::runRecedingHorizon(sc.route, sc.signals, g, vp_, settings, terminal, sc.soc_start,
                                                     dp::Backend::kCuda);
  std::printf("full route: cpu-parallel fuel %.3f g, %.2f s, solve mean %.2f ms; cuda fuel %.3f g, %.2f s, solve "
              "mean %.3f ms max %.3f ms\n",
              cpu.fuel_g, cpu.travel_time_s, cpu.solve_ms_mean, gpu.fuel_g, gpu.travel_time_s, gpu.solve_ms_mean,
              gpu.solve_ms_max);
  ASSERT_EQ(cpu.points.size(), gpu.points.size());
  EXPECT_NEAR(gpu.fuel_g, cpu.fuel_g, 0.001 * cpu.fuel_g);
  EXPECT_NEAR(gpu.travel_time_s, cpu.travel_time_s, 0.001 * cpu.travel_time_s);
  int same_speed = 0;
  for (size_t i = 0; i < cpu.points.size(); ++i) same_speed += cpu.points[i].v_mps == gpu.points[i].v_mps;
  EXPECT_EQ(same_speed, static_cast<int>(cpu.points.size())) << "stations with identical speed";
  EXPECT_EQ(gpu.red_violations, 0);
  EXPECT_EQ(cpu.infeasible_steps, gpu.infeasible_steps);
}

}  // namespace
}  // namespace eco
