// cpu-parallel: OpenMP over all cores, the time axis vectorized.
// Per step k:
//  1. transition table over (v, T_eng, T_bsg) (the paper's kernel 1), one work item per v, with the list of
//     the feasible controls of each v (typically 15 % of them: the rest is pruned before any SoC work);
//  2. one work item per (v, xi) pair; each pair computes the battery current once per distinct battery
//     power, tries the feasible controls in ascending index order and, per control, computes the SoC
//     transition once, then the time axis (all of it, or the nodes of the step's reach box when the caller
//     keeps no tables: dp/reach.hpp) as a shifted stencil:
//     B[l'] = bilerp(J_{k+1}, rows, l') for the nodes the axis reaches, then
//     F[l] = stage + tlerp(B[l + shift], B[l + shift + 1], ft) and a branch-free argmin update.
// The values are bit-for-bit those of cpu-serial (same ECO_HD functions, same order, no contraction):
// bilerp at a node is the same expression whether computed once (here) or twice (interpNext).
#include <omp.h>

#include <algorithm>
#include <vector>

#include "dp/cpu_backends.hpp"
#include "dp/reach.hpp"
#include "dp/solver_common.hpp"

namespace eco::dp {

namespace {

// Time-axis stencil of one (v, xi, control) over the time nodes l_begin .. l_end - 1: the inner loop that
// vectorizes. best/best_c hold the running minimum per time node.
// Compiled for AVX-512, AVX2 and the baseline; the loader picks one at run time (same IEEE results: no FMA).
__attribute__((target_clones("avx512f", "avx2", "default"))) void relaxTimeAxis(
    const float* __restrict j_next, const CellRows& rows, float stage, int shift, int d1, float ft, int l_begin,
    int l_end, int control, float* __restrict b, float* __restrict best, int* __restrict best_c) {
  for (int l = l_begin; l < l_end + d1; ++l) b[l] = bilerp(j_next, rows, shift + l);
  // Branch-free argmin (if-converted by the vectorizer): strict <, so an equal cost keeps the lower index.
  const float* __restrict bn = b + d1;
  for (int l = l_begin; l < l_end; ++l) {
    const float f = stage + tlerp(b[l], bn[l], ft);
    const float old = best[l];
    const int mask = -static_cast<int>(f < old);
    best[l] = f < old ? f : old;
    best_c[l] = (control & mask) | (best_c[l] & ~mask);
  }
}

// State-control evaluations per step below which threads cost more than they save (the coarse test grid
// has ~1e5, the look-ahead grid ~3e5, the paper grid 2.5e7).
constexpr double kMinParallelWork = 2.0e5;

class CpuParallelSolver final : public DpSolver {
 public:
  CpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp)
      : grid_(grid),
        vp_(vp),
        lims_(grid.n_steps),
        n_threads_(omp_get_max_threads()),
        parallel_(static_cast<double>(grid.nVSoc()) * grid.nControls() * grid.n_t >= kMinParallelWork),
        stride_(padded(2 * (grid.n_t + 1) + 2 * grid.nControls())),
        scratch_(static_cast<size_t>(n_threads_) * stride_),
        scratch_c_(static_cast<size_t>(n_threads_) * padded(grid.n_t + 1)),
        current_ok_(static_cast<size_t>(n_threads_) * padded(grid.nControls())) {
    for (StepTable& t : tables_) t.resize(grid);
  }

  Backend backend() const override { return Backend::kCpuParallel; }

  // One parallel region per solve and one barrier per step: the work items of step k are the transition
  // rows of step k-1 (first, so they are handed out first) and the (v, xi) pairs of step k, which read the
  // rows of step k built during step k+1 (double-buffered tables).
  void solveInto(const HorizonProblem& p, Policy* out) override {
    checkProblem(grid_, p);
    out->resize(p.grid, p.n_steps);
    initTerminal(p, out);
    const GridSpec& g = grid_;
    for (int k = 0; k < p.n_steps; ++k) lims_[k] = stepLimits(p, k);
    reachBoxes(p, vp_, reachableOnly(), &reach_);
    problem_ = &p;
    const int n_last = p.n_steps - 1;
#pragma omp parallel num_threads(n_threads_) if (parallel_)
    {
#pragma omp for schedule(dynamic, 1)
      for (int iv = 0; iv < g.n_v; ++iv) buildRow(n_last, iv, &tables_[n_last % 2]);
      for (int k = n_last; k >= 0; --k) {
        const int n_rows = k > 0 ? g.n_v : 0;
        const int n_items = n_rows + g.nVSoc();
#pragma omp for schedule(dynamic, 1)
        for (int w = 0; w < n_items; ++w) {
          if (w < n_rows) {
            buildRow(k - 1, w, &tables_[(k - 1) % 2]);
          } else {
            relaxPair(k, w - n_rows, tables_[k % 2], out);
          }
        }
      }
    }
    finishPolicy(p, vp_, out);
  }

 private:
  // Kernel 1 of one step: the transition table, and per v the ascending list of its feasible controls (the
  // pruning, typically 15 % of them) with the slot of each one's battery power (controls that draw the
  // same power, i.e. the same T_bsg and gear, share one battery-current evaluation per SoC node).
  struct StepTable {
    std::vector<Transition> table;   // (v, control)
    std::vector<std::int16_t> list;  // per v: feasible controls, ascending
    std::vector<std::int16_t> slot;  // per v and listed control: its power slot
    std::vector<float> power;        // per v: distinct battery powers
    std::vector<int> n_listed, n_slots;
    void resize(const GridSpec& g) {
      const size_t n = static_cast<size_t>(g.n_v) * g.nControls();
      table.resize(n);
      list.resize(n);
      slot.resize(n);
      power.resize(n);
      n_listed.resize(g.n_v);
      n_slots.resize(g.n_v);
    }
  };

  // Per-thread scratch blocks are padded to whole 256-byte units so that two threads never write the same
  // cache line (false sharing on the running minimum halved the speed of two threads).
  static size_t padded(int n) { return (static_cast<size_t>(n) + 63) / 64 * 64 + 64; }

  void buildRow(int k, int iv, StepTable* t) {
    const GridSpec& g = grid_;
    const int nc = g.nControls();
    const size_t base = static_cast<size_t>(iv) * nc;
    Transition* row = t->table.data() + base;
    std::int16_t* list = t->list.data() + base;
    std::int16_t* slot = t->slot.data() + base;
    float* power = t->power.data() + base;
    int n = 0, n_slots = 0;
    const ReachBox& box = reach_[k];
    if (!box.hasSpeed(iv)) {  // a speed the car cannot have there: no pair of it is solved
      t->n_listed[iv] = 0;
      t->n_slots[iv] = 0;
      return;
    }
    for (int c = 0; c < nc; ++c) {
      row[c] = evalTransition(vp_, g, lims_[k], g.v(iv), g.tEng(c / g.n_tb), g.tBsg(c % g.n_tb));
      if (!row[c].feasible) continue;
      int sl = 0;
      while (sl < n_slots && power[sl] != row[c].bat_power_w) ++sl;
      if (sl == n_slots) power[n_slots++] = row[c].bat_power_w;
      slot[n] = static_cast<std::int16_t>(sl);
      list[n++] = static_cast<std::int16_t>(c);
    }
    t->n_listed[iv] = n;
    t->n_slots[iv] = n_slots;
  }

  // J_k and mu_k of one (v, xi) pair over the time nodes of the step's box (kInfeasibleCost elsewhere).
  void relaxPair(int k, int pair, const StepTable& t, Policy* out) {
    const GridSpec& g = grid_;
    const int ns = g.nStates();
    const int nc = g.nControls();
    const float* j_next = out->cost_to_go.data() + static_cast<size_t>(k + 1) * ns;
    const StepLimits& lim = lims_[k];
    const float* windows = problem_->signalWindows(k);
    const int tid = omp_get_thread_num();
    float* b = scratch_.data() + static_cast<size_t>(tid) * stride_;
    float* best = b + (g.n_t + 1);
    float* cur = best + (g.n_t + 1);
    int* best_c = scratch_c_.data() + static_cast<size_t>(tid) * padded(g.n_t + 1);
    std::uint8_t* cur_ok = current_ok_.data() + static_cast<size_t>(tid) * padded(nc);

    const int iv = pair / g.n_soc, isoc = pair % g.n_soc;
    const float soc = g.soc(isoc);
    const ReachBox& box = reach_[k];
    for (int it = 0; it < g.n_t; ++it) {
      best[it] = kInfeasibleCost;
      best_c[it] = kNoControl;
    }
    const size_t base = static_cast<size_t>(iv) * nc;
    const bool solved = box.hasPair(iv, isoc);
    const int n_listed = solved ? t.n_listed[iv] : 0;
    const int n_slots = solved ? t.n_slots[iv] : 0;
    const Transition* row = t.table.data() + base;
    const std::int16_t* list = t.list.data() + base;
    const std::int16_t* slot = t.slot.data() + base;
    const float* power = t.power.data() + base;
    for (int sl = 0; sl < n_slots; ++sl) cur_ok[sl] = socCurrent(vp_, soc, power[sl], &cur[sl]) ? 1 : 0;
    for (int i = 0; i < n_listed; ++i) {
      const int c = list[i];
      const Transition& tr = row[c];
      if (!cur_ok[slot[i]]) continue;
      float soc_next = 0.0f;
      AxisPos ps;
      if (!socFromCurrent(vp_, g, soc, cur[slot[i]], tr.dt_s, lim.snap, &soc_next, &ps)) continue;
      if (windows) {  // a signal ahead: crossings tested per node (one or two steps of a horizon)
        float i_aux = 0.0f;
        if (tr.stops && !auxCurrent(vp_, soc_next, &i_aux)) continue;
        const CellRows rows = cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f);
        for (int it = box.it_lo; it <= box.it_hi; ++it) {
          const float f = tr.stops ? signalStopCandidate(j_next, vp_, g, lim, windows, tr, soc_next, i_aux, it)
                                   : moveCandidate(j_next, g, tr, rows, it, windows);
          if (f < best[it]) {
            best[it] = f;
            best_c[it] = c;
          }
        }
        continue;
      }
      const int d1 = tr.ft_shift > 0.0f ? 1 : 0;
      const int l_end = std::min(g.n_t - tr.it_shift - d1, box.it_hi + 1);  // arrivals within t_f
      if (l_end <= box.it_lo) continue;
      const CellRows rows = cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f);
      relaxTimeAxis(j_next, rows, tr.stage_cost, tr.it_shift, d1, tr.ft_shift, box.it_lo, l_end, c, b, best,
                    best_c);
    }
    float* j = out->cost_to_go.data() + static_cast<size_t>(k) * ns + g.stateIndex(iv, isoc, 0);
    std::int16_t* mu = out->control.data() + static_cast<size_t>(k) * ns + g.stateIndex(iv, isoc, 0);
    for (int it = 0; it < g.n_t; ++it) {
      j[it] = best[it];
      mu[it] = static_cast<std::int16_t>(best_c[it]);
    }
  }

  GridSpec grid_;
  model::VehicleParams vp_;
  StepTable tables_[2];                   // steps of even / odd index
  std::vector<StepLimits> lims_;          // per step
  std::vector<ReachBox> reach_;           // per step: the nodes solved (reach.hpp)
  const HorizonProblem* problem_ = nullptr;  // the problem being solved (its green windows)
  int n_threads_;
  bool parallel_;               // grids too small to pay for a barrier per step run on one thread
  size_t stride_;
  std::vector<float> scratch_;  // per thread: bilinear row B, running minimum, battery current per power slot
  std::vector<int> scratch_c_;  // per thread: running argmin
  std::vector<std::uint8_t> current_ok_;
};

}  // namespace

std::unique_ptr<DpSolver> makeCpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp) {
  return std::make_unique<CpuParallelSolver>(grid, vp);
}

}  // namespace eco::dp
