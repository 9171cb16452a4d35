// The backend factory: the CPU backends of eco_dp and, in CUDA builds, the CUDA backend of eco_gpu behind
// the one DpSolver interface (dp/dp_solver.hpp), chosen at run time, and the corridor DP's recursion for each
// (dp/corridor_relax.hpp). It sits in eco_controller, above both
// libraries (eco_gpu links eco_dp, never this file's library), so the static libraries form no cycle.
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dp/corridor_relax.hpp"
#include "dp/cpu_backends.hpp"
#include "dp/dp_solver.hpp"
#if defined(ECO_HAS_CUDA)
#include "dp/cuda_hook.hpp"
#endif

namespace eco::dp {

std::unique_ptr<DpSolver> makeSolver(Backend b, const GridSpec& grid, const model::VehicleParams& vp) {
  switch (b) {
    case Backend::kCpuSerial:
      return makeCpuSerialSolver(grid, vp);
    case Backend::kCpuParallel:
      return makeCpuParallelSolver(grid, vp);
    case Backend::kCuda:
#if defined(ECO_HAS_CUDA)
      return gpu::makeCudaDpSolver(grid, vp);
#else
      throw std::runtime_error(
          "backend cuda: this build has no CUDA backend (configured without nvcc or with "
          "-DECO_ENABLE_CUDA=OFF)");
#endif
  }
  throw std::invalid_argument("makeSolver: unknown backend");
}

std::unique_ptr<CorridorRelax> makeCorridorRelax(Backend b) {
  if (b != Backend::kCuda) return nullptr;  // the CPU backends: CorridorDp's own OpenMP recursion
#if defined(ECO_HAS_CUDA)
  return gpu::makeCudaCorridorRelax();
#else
  throw std::runtime_error(
      "backend cuda: this build has no CUDA backend (configured without nvcc or with -DECO_ENABLE_CUDA=OFF)");
#endif
}

namespace {

bool cudaUsable(std::string* why) {
#if defined(ECO_HAS_CUDA)
  return gpu::cudaDeviceAvailable(why);
#else
  *why = "built without CUDA";
  return false;
#endif
}

}  // namespace

std::vector<Backend> availableBackends() {
  std::vector<Backend> out{Backend::kCpuSerial, Backend::kCpuParallel};
  std::string why;
  if (cudaUsable(&why)) out.push_back(Backend::kCuda);
  return out;
}

const char* toString(Backend b) {
  switch (b) {
    case Backend::kCpuSerial:
      return "cpu-serial";
    case Backend::kCpuParallel:
      return "cpu-parallel";
    case Backend::kCuda:
      return "cuda";
  }
  return "?";
}

Backend parseBackend(const std::string& name) {
  if (name == "cpu-serial") return Backend::kCpuSerial;
  if (name == "cpu-parallel") return Backend::kCpuParallel;
  if (name == "cuda") return Backend::kCuda;
  if (name == "auto") {
    std::string why;
    if (cudaUsable(&why)) return Backend::kCuda;
    std::fprintf(stderr, "ecodrive: backend auto -> cpu-parallel (no CUDA: %s)\n", why.c_str());
    return Backend::kCpuParallel;
  }
  throw std::invalid_argument("backend '" + name + "': expected cpu-serial, cpu-parallel, cuda or auto");
}

std::vector<Backend> parseBackendList(const std::string& list) {
  if (list == "all") return availableBackends();
  std::vector<Backend> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(parseBackend(item));
  }
  if (out.empty()) throw std::invalid_argument("backend list '" + list + "' is empty");
  return out;
}

}  // namespace eco::dp
