// The corridor DP's recursion on the GPU (gpu/cuda_corridor_dp.cu) against the CPU's (CorridorDp's OpenMP
// recursion): every J entry bitwise equal and the same plan, on urban's corridor as a dp-mpc run solved it, and the
// receding-horizon run of the bench corridor the same with its corridor DP on either.
//
// tests/gpu/data/urban_corridor.mpc is the head of an MPC record (mpc/mpc_record.hpp) of
//   ecodrive run --corridor urban --density none --controller dp-mpc --trip-time-budget 650 --record-mpc FILE
// (21 Dec 2026): its header (options, route), three of its corridor solves (stations 0, 330 and 574: every signal
// ahead, the actuated TL16 and TL19 known only 80 s ahead, the arrival deadline 650 s after the insertion), its
// first horizon solve and an end line for that one.
//
// Prints per comparison the cells compared, the bitwise-equal ones, the largest absolute and relative differences
// and each path's solve time (CorridorDp::lastSolveMs: the whole solve, the transfers included). Skips (with the
// reason) where no CUDA device is usable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "dp/corridor_dp.hpp"
#include "dp/corridor_relax.hpp"
#include "dp/cuda_hook.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/transition.hpp"
#include "mpc/config.hpp"
#include "mpc/dp_mpc.hpp"
#include "mpc/mpc_record.hpp"
#include "params/vehicle_config.hpp"

namespace eco {
namespace {

std::uint32_t bitsOf(float x) {
  std::uint32_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// J of two solves of the same problem, entry by entry.
struct TableAgreement {
  size_t cells = 0, bitwise_equal = 0, feasibility_mismatch = 0;
  double max_abs_diff = 0.0, max_rel_diff = 0.0;  // where both are feasible

  TableAgreement(const dp::CorridorDp& cpu, const dp::CorridorDp& gpu) {
    cells = cpu.tableFloats();
    const float* a = cpu.table();
    const float* b = gpu.table();
    for (size_t i = 0; i < cells; ++i) {
      if (bitsOf(a[i]) == bitsOf(b[i])) ++bitwise_equal;
      const bool fa = a[i] < dp::kFeasibleLimit, fb = b[i] < dp::kFeasibleLimit;
      if (fa != fb) ++feasibility_mismatch;
      if (!fa || !fb) continue;
      const double d = std::fabs(static_cast<double>(a[i]) - b[i]);
      max_abs_diff = std::max(max_abs_diff, d);
      max_rel_diff = std::max(max_rel_diff, d / std::max(1e-6, std::fabs(static_cast<double>(a[i]))));
    }
  }
};

class CudaCorridorDp : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!gpu::cudaDeviceAvailable(&why)) GTEST_SKIP() << "no CUDA device: " << why;
    vp_ = params::loadVehicle(params::defaultVehicleIni());
    std::vector<mpcrec::Solve> solves;
    mpcrec::read(std::string(ECO_SOURCE_DIR) + "/tests/gpu/data/urban_corridor.mpc", &header_, &solves);
    ASSERT_EQ(solves.size(), 1u);
    recorded_ = solves.front().corridor_before;
    ASSERT_EQ(recorded_.size(), 3u);
    route_ = route::buildRoute(header_.route);
    const mpc::DpMpcContext context = header_.context(vp_);
    grid_ = mpc::horizonGrid(header_.config, route_, context);
    settings_ = header_.config.settings();
    settings_.v_min_moving_mps = context.v_min_moving_mps;
    options_ = mpc::corridorOptions(header_.config, context);
  }

  // The urban corridor DP as dp-mpc builds it, on the CPU's cores or on the device.
  std::unique_ptr<dp::CorridorDp> corridor(bool on_device) const {
    auto c = std::make_unique<dp::CorridorDp>(route_, grid_, vp_, settings_, options_);
    if (on_device) c->setRelax(dp::makeCorridorRelax(dp::Backend::kCuda));
    return c;
  }

  // Solves one problem on both and expects the same table to the bit and the same plans from the solve's state.
  void expectSameSolve(dp::CorridorDp& cpu, dp::CorridorDp& gpu, const mpcrec::CorridorSolve& c, double deadline_s,
                       const std::string& what) {
    cpu.solve(c.station, c.t_s, c.signals, deadline_s);
    gpu.solve(c.station, c.t_s, c.signals, deadline_s);
    ASSERT_TRUE(cpu.solved() && gpu.solved()) << what;
    ASSERT_EQ(cpu.tableFloats(), gpu.tableFloats()) << what;
    const TableAgreement t(cpu, gpu);
    std::printf("corridor DP %s: %zu cells (%d stations x %d speeds x %d times), bitwise equal %zu, feasibility "
                "mismatches %zu, max abs diff %.3g, max rel diff %.3g; solve ms: cpu-parallel %.2f, cuda %.2f\n",
                what.c_str(), t.cells, route_.stations() - c.station, cpu.grid().n_v, cpu.grid().n_t, t.bitwise_equal,
                t.feasibility_mismatch, t.max_abs_diff, t.max_rel_diff, cpu.lastSolveMs(), gpu.lastSolveMs());
    EXPECT_GT(t.cells, 0u) << what;
    EXPECT_EQ(t.bitwise_equal, t.cells) << what;
    EXPECT_EQ(t.feasibility_mismatch, 0u) << what;
    size_t longest = 0;
    const dp::GridSpec& cg = cpu.grid();
    for (int iv = 0; iv < cg.n_v; ++iv) {  // the plans from every speed node at the solve's time
      const auto a = cpu.plan(c.station, cg.v(iv), c.t_s);
      const auto b = gpu.plan(c.station, cg.v(iv), c.t_s);
      ASSERT_EQ(a.size(), b.size()) << what << ", plan from " << cg.v(iv) << " m/s";
      for (size_t i = 0; i < a.size(); ++i) {
        const std::string at = what + ", plan from " + std::to_string(cg.v(iv)) + " m/s, point " + std::to_string(i);
        EXPECT_EQ(a[i].station, b[i].station) << at;
        EXPECT_EQ(a[i].t_s, b[i].t_s) << at;
        EXPECT_EQ(a[i].v_mps, b[i].v_mps) << at;
        EXPECT_EQ(a[i].wait_s, b[i].wait_s) << at;
        EXPECT_EQ(a[i].cost, b[i].cost) << at;
      }
      longest = std::max(longest, a.size());
    }
    std::printf("  plans from its %d speed nodes equal; the longest %zu stations\n", cg.n_v, longest);
    EXPECT_GT(longest, 1u) << what << ": no plan leaves the solve's station, the comparison shows nothing";
  }

  model::VehicleParams vp_{};
  mpcrec::Header header_;
  std::vector<mpcrec::CorridorSolve> recorded_;
  route::Route route_;
  dp::GridSpec grid_{};
  dp::DpSettings settings_;
  dp::CorridorOptions options_;
};

// The recorded solves in the order that grows the device's buffers at each (the latest station first), then the
// insertion's again without the deadline and with one 40 s before its free plan's arrival.
TEST_F(CudaCorridorDp, UrbanSolvesAreTheCpusToTheBit) {
  auto cpu = corridor(false), gpu = corridor(true);
  for (auto it = recorded_.rbegin(); it != recorded_.rend(); ++it) {
    expectSameSolve(*cpu, *gpu, *it, it->arrival_deadline_s,
                    "urban from station " + std::to_string(it->station) + ", recorded deadline");
  }
  const mpcrec::CorridorSolve& first = recorded_.front();
  expectSameSolve(*cpu, *gpu, first, dp::kNoDeadline_s, "urban from station 0, no deadline");
  const auto free_plan = cpu->plan(first.station, 0.0f, first.t_s);
  ASSERT_EQ(static_cast<int>(free_plan.size()), route_.stations()) << "the free plan must reach the route's end";
  const double hurried_s = free_plan.back().t_s - 40.0;
  expectSameSolve(*cpu, *gpu, first, hurried_s, "urban from station 0, deadline 40 s before the free arrival");
  const auto hurried = gpu->plan(first.station, 0.0f, first.t_s);
  ASSERT_FALSE(hurried.empty());
  std::printf("urban corridor plan from rest: %.1f s free, %.1f s with the deadline at %.1f s\n",
              free_plan.back().t_s - first.t_s, hurried.back().t_s - first.t_s, hurried_s - first.t_s);
}

// The closed loop through DpMpc: the bench corridor's receding-horizon run with the corridor DP, its horizons on
// cpu-parallel and the corridor on the CPU's cores, against cuda for both: the standard of the horizon backends'
// own full-route run (CudaEquivalence.FullRouteRecedingHorizonMatchesCpu), the same speed at every station.
TEST_F(CudaCorridorDp, BenchRunWithTheCorridorOnTheDevice) {
  dp::GridOptions opt;
  const dp::GridSpec g = dp::makeGrid(opt, vp_);
  const dp::DpSettings settings;
  const dp::BenchScenario sc = dp::makeBenchScenario(g, vp_);
  const dp::RouteValue terminal = dp::loadOrSolveRouteDp(sc.route, g, vp_, settings, sc.soc_start);
  dp::CorridorOptions co;
  co.soc_nominal = sc.soc_start;
  const mpc::RunResult cpu = mpc::runRecedingHorizon(sc.route, sc.signals, g, vp_, settings, terminal, sc.soc_start,
                                                     dp::Backend::kCpuParallel, nullptr, &co);
  const mpc::RunResult gpu = mpc::runRecedingHorizon(sc.route, sc.signals, g, vp_, settings, terminal, sc.soc_start,
                                                     dp::Backend::kCuda, nullptr, &co);
  std::printf("bench run with the corridor DP: cpu-parallel fuel %.3f g, %.2f s; cuda fuel %.3f g, %.2f s\n",
              cpu.fuel_g, cpu.travel_time_s, gpu.fuel_g, gpu.travel_time_s);
  ASSERT_EQ(cpu.points.size(), gpu.points.size());
  for (size_t i = 0; i < cpu.points.size(); ++i) {
    EXPECT_EQ(cpu.points[i].v_mps, gpu.points[i].v_mps) << "station " << cpu.points[i].station;
    EXPECT_EQ(cpu.points[i].t_s, gpu.points[i].t_s) << "station " << cpu.points[i].station;
  }
  EXPECT_NEAR(gpu.fuel_g, cpu.fuel_g, 0.001 * cpu.fuel_g);
  EXPECT_EQ(gpu.red_violations, 0);
  EXPECT_EQ(cpu.infeasible_steps, gpu.infeasible_steps);
}

}  // namespace
}  // namespace eco
