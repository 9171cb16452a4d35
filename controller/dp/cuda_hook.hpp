#pragma once
// The hook through which makeSolver() and makeCorridorRelax() (backend/solver_factory.cpp) reach the CUDA backend
// (gpu/, library eco_gpu). It exists only in CUDA builds (ECO_HAS_CUDA, set on eco_gpu and eco_controller); gpu/
// implements its functions in its .cu files. Plain C++: no CUDA header is included by controller/.
#if defined(ECO_HAS_CUDA)
#include <memory>
#include <string>

#include "dp/corridor_relax.hpp"
#include "dp/dp_solver.hpp"

namespace eco::gpu {

// A CUDA DpSolver for grid (buffers allocated once for grid.n_steps steps). Throws std::runtime_error
// with the CUDA error text when no device is usable (none, driver too old, out of memory).
std::unique_ptr<dp::DpSolver> makeCudaDpSolver(const dp::GridSpec& grid, const model::VehicleParams& vp);

// The corridor DP's backward recursion on the device (gpu/cuda_corridor_dp.cu). Throws std::runtime_error with
// the reason when no device is usable.
std::unique_ptr<dp::CorridorRelax> makeCudaCorridorRelax();

// True when at least one CUDA device can run the kernels; *why (if not null) gets the reason when not.
bool cudaDeviceAvailable(std::string* why);

}  // namespace eco::gpu
#endif
