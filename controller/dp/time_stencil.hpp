#pragma once
// The inner work of cpu-parallel for one (v, xi) pair, and the corridor DP's over one time axis, vectorized
// with Google Highway: one binary holds AVX-512, AVX2, SSE4 and baseline versions and picks the best the CPU
// has at run time.
//
//  1. socCells: for every listed control of the pair's speed, the SoC after the step and its cell on the
//     SoC axis (transition.hpp's socFromCurrent, the same ECO_HD function, compiled per instruction set so
//     that the compiler vectorizes it across the controls);
//  2. relaxStencils: per control whose next state lies on the grid, the candidates
//       F[l] = stage + tlerp(bilerp(J_{k+1}, rows, l + shift), bilerp(J_{k+1}, rows, l + shift + d1), ft)
//     over the time nodes l of the step's box before the control's arrival limit, a vector of time nodes
//     at a time, and the running argmin (strict <, controls in ascending index: ties keep the lowest). At
//     a signal, only the nodes whose arrival falls in a green window (moveCandidate).
//
// The arithmetic is transition.hpp's bilerp / tlerp / lerpFeasible op for op (no FMA: the build has
// -ffp-contract=off), so the result is cpu-serial's to the bit (tests/unit/test_dp_solver.cpp).
// Two bit sets per row of J_{k+1} (rowBits) let the kernel skip a vector of time nodes whose candidates
// are all provably kInfeasibleCost (lerpFeasible with no feasible end that its fraction may use is exactly
// kInfeasibleCost, and such a candidate never beats the initial kInfeasibleCost), and take the plain lerp
// for all three axes where all four corners are safe: |J| < kSafeCost, so far below kFeasibleLimit that no
// lerp of such values (a few roundings of at most 2 each at this magnitude) reaches it, and lerpFeasible
// is then the plain lerp, by its definition.
#include <cstdint>

#include "dp/grid.hpp"
#include "dp/transition.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

// Lanes of the widest vector any target uses: the padding callers give the arrays below.
constexpr int kMaxStencilLanes = 16;

// The listed (feasible) controls of one speed node of one step, structure of arrays, ascending control
// index. Speed-axis rows are iv * n_soc of the next state's two speed corners (equal when fv == 0).
struct ControlList {
  const float* dt_s;
  const std::int32_t* slot;  // battery-power slot (index into the pair's currents)
  const std::int32_t* row_v0;
  const std::int32_t* row_v1;
  const float* fv;
  const float* ft;
  const float* stage;
  const std::int32_t* shift;
  const std::int32_t* d1;     // 1 when ft > 0 (the second time corner is read)
  const std::int32_t* l_end;  // first time node whose arrival lies beyond t_f (exclusive)
  const std::int32_t* stops;  // 1: v_{k+1} == 0
  const std::int16_t* control;
  int n;
};

constexpr float kSafeCost = kFeasibleLimit - 64.0f;

// The bits of one row of J_{k+1} over its n_t (<= 63) time nodes: bits[0] bit t: J[t] < kFeasibleLimit
// (feasible); bits[1] bit t: |J[t]| < kSafeCost.
inline void rowBits(const float* j, int n_t, std::uint64_t* bits) {
  std::uint64_t feasible = 0, safe = 0;
  for (int t = 0; t < n_t; ++t) {
    feasible |= static_cast<std::uint64_t>(j[t] < kFeasibleLimit) << t;
    safe |= static_cast<std::uint64_t>(j[t] < kSafeCost && j[t] > -kSafeCost) << t;
  }
  bits[0] = feasible;
  bits[1] = safe;
}

// Per listed control of one pair: the next state's SoC cell (socCells' output; arrays of n +
// kMaxStencilLanes).
struct SocCells {
  float* soc_next;     // SoC after the step
  std::int32_t* isoc;  // lower SoC node
  float* fs;           // fraction (0: on the node)
  std::int32_t* ok;    // 1: current within limits and the next SoC on the grid
};

// For SoC soc and the currents cur[slot] (cur_ok[slot]: within the limits) of the pair.
void socCells(const model::VehicleParams& vp, const GridSpec& g, float soc, float snap, const float* cur,
              const std::int32_t* cur_ok, const ControlList& list, const SocCells& out);

// Relaxes best[l] / best_c[l] for l in [it_lo, min(l_end, it_end)) with the controls of `list` whose cell is ok.
// j_next: J_{k+1}, row r at r * n_t, readable kMaxStencilLanes + 1 floats beyond its last row;
// row_feasible: per row r its rowBits at 2 r; best and best_c readable and writable up to
// index n_t + kMaxStencilLanes.
// windows: the green windows of a signal at the step's end (transition.hpp's greenAtTime), else nullptr;
// with windows, the controls that stop at the line are left to the caller (signalStopCandidate).
void relaxStencils(const float* j_next, const std::uint64_t* row_feasible, const GridSpec& g, const float* windows,
                   const ControlList& list, const SocCells& cells, int it_lo, int it_end, float* best,
                   std::int32_t* best_c);

// A control that stops at a signal's line (v_{k+1} == 0), for one pair: signalStopCandidate's inputs.
struct SignalStop {
  float stage;     // stage cost
  int shift;       // whole time nodes of the step
  float ft;        // time fraction
  float soc_next;  // SoC on arrival at the line
  float i_aux_a;   // auxCurrent at soc_next
  int control;
};

// Relaxes best / best_c for it in [it_lo, it_end) with signalStopCandidate of each stop, merged as (cost,
// control index) pairs (the result of one ascending scan with strict <, in whatever order the controls
// come). j_next: J_{k+1} (layout of grid.hpp); windows: the signal's green windows.
void relaxSignalStops(const float* j_next, const model::VehicleParams& vp, const GridSpec& g, float gamma, float snap,
                      const float* windows, const SignalStop* stops, int n, int it_lo, int it_end, float* best,
                      std::int32_t* best_c);

// The corridor DP's recursion over one time axis (dp/corridor_dp.hpp), no signal at the step's end:
//   row[it] = min(row[it], stage + interpNext(j_next, rows, it + shift, ft))   for it in [0, end),
// transition.hpp's expression op for op (the same values as the scalar loop, to the bit). end must keep
// every read inside the rows: end <= n_t - shift - (ft > 0).
void relaxTimeRow(const float* j_next, const CellRows& rows, int shift, float ft, float stage, int end, float* row);

// Name of the instruction set the dispatcher chose on this CPU ("AVX3", "AVX2", ...), for the bench.
const char* stencilTarget();

}  // namespace eco::dp
