// cpu-parallel: OpenMP over all cores, the time axis vectorized.
// Per step k:
//  1. transition table over (v, T_eng, T_bsg) (the paper's kernel 1), OpenMP over v, with the list of the
//     feasible controls of each v (typically 15 % of them: the rest is pruned before any SoC work);
//  2. OpenMP over the (v, xi) pairs; each pair tries the controls in ascending index order and, per
//     control, computes the SoC transition once, then the whole time axis as a shifted stencil:
//     B[l'] = bilerp(J_{k+1}, rows, l') for the nodes the axis reaches, then
//     F[l] = stage + tlerp(B[l + shift], B[l + shift + 1], ft) and a branch-free argmin update.
// The values are bit-for-bit those of cpu-serial (same ECO_HD functions, same order, no contraction):
// bilerp at a node is the same expression whether computed once (here) or twice (interpNext).
#include <omp.h>

#include <vector>

#include "dp/cpu_backends.hpp"
#include "dp/solver_common.hpp"

namespace eco::dp {

namespace {

// Time-axis stencil of one (v, xi, control): the inner loop that vectorizes. best/best_c hold the running
// minimum per time node.
// Compiled for AVX2 and for the baseline; the loader picks one at run time (same IEEE results: no FMA).
__attribute__((target_clones("avx2", "default"))) void relaxTimeAxis(const float* __restrict j_next, const CellRows& rows, float stage, int shift, int d1, float ft,
                   int n_out, int control, float* __restrict b, float* __restrict best, int* __restrict best_c) {
  const int n_b = n_out + d1;
  const float* a0 = j_next + rows.r00 + shift;
  const float* a1 = j_next + rows.r01 + shift;
  const float* b0 = j_next + rows.r10 + shift;
  const float* b1 = j_next + rows.r11 + shift;
  const float fs = rows.fs, fv = rows.fv;
  for (int l = 0; l < n_b; ++l) {
    const float a = a0[l] + fs * (a1[l] - a0[l]);
    const float c = b0[l] + fs * (b1[l] - b0[l]);
    b[l] = a + fv * (c - a);
  }
  // Branch-free argmin (if-converted by the vectorizer): strict <, so an equal cost keeps the lower index.
  const float* __restrict bn = b + d1;
  for (int l = 0; l < n_out; ++l) {
    const float f = stage + tlerp(b[l], bn[l], ft);
    const float old = best[l];
    const int mask = -static_cast<int>(f < old);
    best[l] = f < old ? f : old;
    best_c[l] = (control & mask) | (best_c[l] & ~mask);
  }
}

class CpuParallelSolver final : public DpSolver {
 public:
  CpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp)
      : grid_(grid),
        vp_(vp),
        table_(static_cast<size_t>(grid.n_v) * grid.nControls()),
        feasible_(static_cast<size_t>(grid.n_v) * grid.nControls()),
        n_feasible_(grid.n_v),
        phi_(grid.n_t),
        next_green_(grid.n_t + 1),
        n_threads_(omp_get_max_threads()),
        scratch_(static_cast<size_t>(n_threads_) * 2 * (grid.n_t + 1)),
        scratch_c_(static_cast<size_t>(n_threads_) * (grid.n_t + 1)) {}

  Backend backend() const override { return Backend::kCpuParallel; }

  void solveInto(const HorizonProblem& p, Policy* out) override {
    checkProblem(grid_, p);
    out->resize(p.grid, p.n_steps);
    initTerminal(p, out);
    const GridSpec g = grid_;
    const int ns = g.nStates();
    const int nc = g.nControls();
    for (int k = p.n_steps - 1; k >= 0; --k) {
      const float* j_next = out->cost_to_go.data() + static_cast<size_t>(k + 1) * ns;
      float* j = out->cost_to_go.data() + static_cast<size_t>(k) * ns;
      std::int16_t* mu = out->control.data() + static_cast<size_t>(k) * ns;
      const StepLimits lim = stepLimits(p, k);
      const bool signal = lim.end_feature == kEndSignal;
      if (signal) nextGreenNodes(p.green.data() + static_cast<size_t>(k) * g.n_t, g.n_t, next_green_.data());
      penaltyRow(p, k, phi_.data());
      Transition* table = table_.data();
#pragma omp parallel num_threads(n_threads_)
      {
#pragma omp for schedule(dynamic, 1)
        for (int iv = 0; iv < g.n_v; ++iv) {
          // The row of speed iv, and the ascending list of its feasible controls (the pruning).
          Transition* row = table + static_cast<size_t>(iv) * nc;
          std::int16_t* list = feasible_.data() + static_cast<size_t>(iv) * nc;
          int n = 0;
          for (int c = 0; c < nc; ++c) {
            row[c] = evalTransition(vp_, g, lim, g.v(iv), g.tEng(c / g.n_tb), g.tBsg(c % g.n_tb));
            if (row[c].feasible) list[n++] = static_cast<std::int16_t>(c);
          }
          n_feasible_[iv] = n;
        }
        const int tid = omp_get_thread_num();
        float* b = scratch_.data() + static_cast<size_t>(tid) * 2 * (g.n_t + 1);
        float* best = b + (g.n_t + 1);
        int* best_c = scratch_c_.data() + static_cast<size_t>(tid) * (g.n_t + 1);
#pragma omp for schedule(dynamic, 4)
        for (int pair = 0; pair < g.nVSoc(); ++pair) {
          const int iv = pair / g.n_soc, isoc = pair % g.n_soc;
          const float soc = g.soc(isoc);
          for (int it = 0; it < g.n_t; ++it) {
            best[it] = kInfeasibleCost;
            best_c[it] = kNoControl;
          }
          const Transition* row = table + static_cast<size_t>(iv) * nc;
          const std::int16_t* list = feasible_.data() + static_cast<size_t>(iv) * nc;
          for (int i = 0; i < n_feasible_[iv]; ++i) {
            const int c = list[i];
            const Transition& tr = row[c];
            float soc_next = 0.0f;
            AxisPos ps;
            if (!socTransition(vp_, g, soc, tr.bat_power_w, tr.dt_s, lim.snap, &soc_next, &ps)) continue;
            if (signal && tr.stops) {
              for (int it = 0; it < g.n_t; ++it) {
                const float f = signalStopCandidate(j_next, vp_, g, lim, next_green_.data(), tr, soc_next, it);
                if (f < best[it]) {
                  best[it] = f;
                  best_c[it] = c;
                }
              }
              continue;
            }
            const int d1 = tr.ft_shift > 0.0f ? 1 : 0;
            const int n_out = g.n_t - tr.it_shift - d1;
            if (n_out <= 0) continue;
            const CellRows rows = cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f);
            relaxTimeAxis(j_next, rows, tr.stage_cost, tr.it_shift, d1, tr.ft_shift, n_out, c, b, best, best_c);
          }
          const int base = g.stateIndex(iv, isoc, 0);
          for (int it = 0; it < g.n_t; ++it) {
            j[base + it] = best[it] + phi_[it];
            mu[base + it] = static_cast<std::int16_t>(best_c[it]);
          }
        }
      }
    }
    finishPolicy(p, vp_, out);
  }

 private:
  GridSpec grid_;
  model::VehicleParams vp_;
  std::vector<Transition> table_;        // kernel 1: (v, control)
  std::vector<std::int16_t> feasible_;   // per v: feasible control indices, ascending
  std::vector<int> n_feasible_;
  std::vector<float> phi_;
  std::vector<std::int16_t> next_green_;
  int n_threads_;
  std::vector<float> scratch_;  // per thread: bilinear row B and running minimum
  std::vector<int> scratch_c_;  // per thread: running argmin
};

}  // namespace

std::unique_ptr<DpSolver> makeCpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp) {
  return std::make_unique<CpuParallelSolver>(grid, vp);
}

}  // namespace eco::dp
