#pragma once
// Where the corridor DP's backward recursion runs (dp/corridor_dp.hpp). Without a CorridorRelax, CorridorDp::solve
// relaxes the stations on the CPU's cores (one OpenMP team, Highway time rows); with one, the recursion runs there:
// the CUDA backend's (gpu/cuda_corridor_dp.cu) takes the timed steps once, then at each solve J at the route's end
// and the signals' windows, runs one kernel per station on the device and returns the whole value table. Both
// evaluate dp/corridor_cell.hpp, so the table is the CPU's to the bit. Plain C++: no CUDA header.
#include <cstdint>
#include <memory>
#include <vector>

#include "dp/corridor_cell.hpp"
#include "dp/dp_solver.hpp"
#include "dp/grid.hpp"
#include "model/vehicle_params.hpp"
#include "route/route.hpp"

namespace eco::dp {

// The timed steps of every station's step s -> s + 1 (s = 0 .. n_stations - 2), built once by CorridorDp's
// constructor: station s, speed node iv has steps[begin[s * (n_v + 1) + iv] .. begin[s * (n_v + 1) + iv + 1]),
// its feasible controls in ascending index (none for a node faster than the limit at s).
struct CorridorSteps {
  int n_v = 0;
  std::vector<int> begin;
  std::vector<CorridorStep> steps;
  std::vector<std::uint8_t> signal;  // per station s: 1 when station s + 1 holds a signal (its windows apply)
  CorridorWait wait{};
};

// One solve: stations first .. last of the route (last: the route's end), the time axis of grid (n_t nodes of
// dt_grid_s from the solve's time), J at the route's end and each station's windows.
struct CorridorSolveInput {
  int first_station = 0, last_station = 0;
  GridSpec grid;
  const float* j_end = nullptr;  // n_v * n_t: iv * n_t + it
  // Per station first .. last - 1 (index s - first): the windows of the signal at s + 1, relative to the
  // solve's time, sorted and disjoint (empty where no signal).
  const std::vector<std::vector<route::GreenWindow>>* windows = nullptr;
};

class CorridorRelax {
 public:
  virtual ~CorridorRelax() = default;
  // Takes the steps and the vehicle (copied where the recursion runs); before the first solve.
  virtual void setSteps(const CorridorSteps& steps, const model::VehicleParams& vp) = 0;
  // J of stations first .. last, (s - first) * n_v * n_t + iv * n_t + it (dp/corridor_dp.hpp's layout), owned by
  // this object and valid until its next solve. Throws std::runtime_error when the device fails.
  virtual const float* solve(const CorridorSolveInput& in) = 0;
};

// The corridor DP's recursion for a DP backend: the device's with kCuda, nullptr (the CPU's cores) otherwise.
// Throws std::runtime_error for kCuda when not built with CUDA or no device is usable. Defined with makeSolver
// (backend/solver_factory.cpp, eco_controller).
std::unique_ptr<CorridorRelax> makeCorridorRelax(Backend b);

}  // namespace eco::dp
