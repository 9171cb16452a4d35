// Backend selection in a CUDA build: with a device, `cuda` builds and solves; without one, `cuda` fails
// with a message that says why, and `auto` falls back to cpu-parallel. Both branches are real checks;
// which one runs depends on the machine (CI has no GPU, the device runs have one).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "dp/cuda_hook.hpp"
#include "dp/dp_solver.hpp"
#include "params/vehicle_config.hpp"

namespace eco {
namespace {

TEST(CudaSelection, CudaOrAClearFallback) {
  const model::VehicleParams vp = params::loadVehicle(params::defaultVehicleIni());
  dp::GridOptions opt;
  opt.sizes = dp::kCoarseSizes;
  const dp::GridSpec g = dp::makeGrid(opt, vp);
  std::string why;
  if (gpu::cudaDeviceAvailable(&why)) {
    EXPECT_EQ(dp::parseBackend("auto"), dp::Backend::kCuda);
    auto solver = dp::makeSolver(dp::Backend::kCuda, g, vp);
    EXPECT_EQ(solver->backend(), dp::Backend::kCuda);
    const auto all = dp::availableBackends();
    EXPECT_EQ(all.back(), dp::Backend::kCuda);
  } else {
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(dp::parseBackend("auto"), dp::Backend::kCpuParallel);
    try {
      dp::makeSolver(dp::Backend::kCuda, g, vp);
      FAIL() << "makeSolver(cuda) succeeded without a usable device";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("backend cuda"), std::string::npos) << e.what();
    }
    for (auto b : dp::availableBackends()) EXPECT_NE(b, dp::Backend::kCuda);
  }
}

}  // namespace
}  // namespace eco
