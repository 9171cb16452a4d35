#pragma once
// Factories of the two CPU backends (used by makeSolver; tests may call them directly).
#include <memory>

#include "dp/dp_solver.hpp"

namespace eco::dp {

std::unique_ptr<DpSolver> makeCpuSerialSolver(const GridSpec& grid, const model::VehicleParams& vp);
std::unique_ptr<DpSolver> makeCpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp);

}  // namespace eco::dp
