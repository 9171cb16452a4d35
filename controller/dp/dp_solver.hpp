#pragma once
// The DP solver interface and its backends, chosen at run time.
//
//   cpu-serial    the paper's 5-deep nested loop (v, xi, t, T_eng, T_bsg) with its break conditions:
//                 the reference, simple and obviously right (dp/cpu_serial.cpp).
//   cpu-parallel  OpenMP over all cores: per step a transition table over (v, T_eng, T_bsg) (the paper's
//                 kernel 1), then per (v, xi, control) the interpolation weights and the time shift are
//                 shared by the whole time axis, so the loop over t is a vectorized shifted stencil
//                 (dp/cpu_parallel.cpp).
//   cuda          gpu/ (eco_gpu), present only when built with CUDA; makeSolver reaches it through
//                 eco::gpu::makeCudaDpSolver (dp/cuda_hook.hpp, a plain C++ header).
//
// The interface and the CPU backends are in eco_dp; the factory below (makeSolver, availableBackends and
// the backend names) is in eco_controller (backend/solver_factory.cpp), above eco_dp and eco_gpu.
//
// Every backend returns the same Policy for the same problem: they call the same ECO_HD functions of
// dp/transition.hpp in the same order, the build has no floating-point contraction (-ffp-contract=off,
// nvcc -fmad=false), and ties go to the lowest control index (strict < while trying controls in
// ascending index order).
//
// A solver owns its work buffers, sized once for its GridSpec in the constructor; solveInto() reuses
// the caller's Policy storage, so an MPC step allocates nothing.
#include <memory>
#include <string>
#include <vector>

#include "dp/horizon_problem.hpp"
#include "dp/policy.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

enum class Backend { kCpuSerial, kCpuParallel, kCuda };

class DpSolver {
 public:
  virtual ~DpSolver() = default;
  virtual Backend backend() const = 0;
  // Backward recursion over problem p into *out (resized as needed). p.grid must equal the solver's
  // grid in every field except n_steps, and p.n_steps <= the solver's grid.n_steps; otherwise throws
  // std::invalid_argument. Sets out->status from the initial state.
  virtual void solveInto(const HorizonProblem& p, Policy* out) = 0;
  // K independent problems (different states, routes, SPaT). The default solves them one by one;
  // the CUDA backend overrides it with one batched launch. out is resized to problems.size().
  virtual void solveBatch(const std::vector<HorizonProblem>& problems, std::vector<Policy>* out);

  // What the caller reads of later solves (Policy's "tables held"). true (the default): every layer of the
  // cost-to-go and control tables. false: the status, first command and violation only, plus the
  // cost-to-go of one position (setHostLayer): the cuda backend then downloads a few bytes instead of the
  // whole tables (4.4 MB on the paper grid); the CPU backends, where no layer is kept either, solve only
  // the nodes the measured state can reach (reach.hpp), and the rest of their tables is not meaningful.
  void setKeepTables(bool keep) { keep_tables_ = keep; }
  // With the tables off: also keep J_k of position k (the problem's last position when its horizon is
  // shorter; -1: none). Throws std::invalid_argument below -1.
  void setHostLayer(int k) {
    checkHostLayer(k);
    host_layer_ = k;
  }

  Policy solve(const HorizonProblem& p) {
    Policy out;
    solveInto(p, &out);
    return out;
  }

 protected:
  static void checkHostLayer(int k);
  bool keepTables() const { return keep_tables_; }
  int hostLayer() const { return host_layer_; }
  // The caller reads the first command and status only: no table, no layer.
  bool reachableOnly() const { return !keep_tables_ && host_layer_ < 0; }

 private:
  bool keep_tables_ = true;
  int host_layer_ = -1;
};

// Builds a solver. kCuda throws std::runtime_error when not built with CUDA or when no usable device
// is present (message says which); the CPU backends throw only on a bad grid.
std::unique_ptr<DpSolver> makeSolver(Backend b, const GridSpec& grid, const model::VehicleParams& vp);

// Backends usable here: cpu-serial, cpu-parallel, and cuda only if built with CUDA and a device exists.
std::vector<Backend> availableBackends();

// "cpu-serial", "cpu-parallel", "cuda".
const char* toString(Backend b);
// Parses one name; "auto" gives cuda when available, else cpu-parallel, and prints a one-line notice
// to stderr when it falls back. Throws std::invalid_argument for an unknown name.
Backend parseBackend(const std::string& name);
// Comma-separated list ("cpu-serial,cpu-parallel"); "all" = availableBackends().
std::vector<Backend> parseBackendList(const std::string& list);

}  // namespace eco::dp
