// cpu-parallel: OpenMP over all cores, SIMD over controls and the time axis (dp/time_stencil.hpp).
// Per step k:
//  1. transition table over (v, T_eng, T_bsg) (the paper's kernel 1), one work item per v, with the list of
//     the feasible controls of each v (typically 15 % of them: the rest is pruned before any SoC work);
//     kept per set of step limits across steps and solves (dp/table_slots.hpp), each row built when a reach
//     box first needs it;
//  2. one work item per (v, xi) pair; the battery current once per distinct battery power (kept with the
//     table), the SoC cell of every listed control (vectorized across controls), then the time stencils
//     of the controls whose next state lies on the grid, over the time axis (all of it, or the nodes of
//     the step's reach box when the caller keeps no tables: dp/reach.hpp), reading J_{k+1} from a padded
//     copy with per-row feasibility bits (kept here, double-buffered, beside the Policy's tables); at a
//     signal, the controls that stop at the line last.
// The values are bit-for-bit those of cpu-serial (same arithmetic, same order, no contraction).
#include <omp.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "dp/cpu_backends.hpp"
#include "dp/reach.hpp"
#include "dp/solver_common.hpp"
#include "dp/table_slots.hpp"
#include "dp/time_stencil.hpp"

namespace eco::dp {

namespace {

// State-control evaluations per step below which threads cost more than they save (the coarse test grid
// has ~1e5, the look-ahead grid ~3e5, the paper grid 2.5e7).
constexpr double kMinParallelWork = 2.0e5;

class CpuParallelSolver final : public DpSolver {
 public:
  CpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp)
      : grid_(grid),
        vp_(vp),
        slots_(std::max(kKeptTables, grid.n_steps), grid.n_v),
        cache_(static_cast<size_t>(slots_.capacity())),
        lims_(grid.n_steps),
        n_threads_(omp_get_max_threads()),
        parallel_(static_cast<double>(grid.nVSoc()) * grid.nControls() * grid.n_t >= kMinParallelWork),
        stride_(padded(grid.n_t + kMaxStencilLanes)),
        stride_c_(padded(grid.n_t + kMaxStencilLanes)),
        scratch_(static_cast<size_t>(n_threads_) * stride_),
        scratch_c_(static_cast<size_t>(n_threads_) * stride_c_) {
    const size_t cells = static_cast<size_t>(n_threads_) * (grid.nControls() + kMaxStencilLanes);
    cell_soc_.resize(cells);
    cell_fs_.resize(cells);
    cell_isoc_.resize(cells);
    cell_ok_.resize(cells);
    stops_.resize(static_cast<size_t>(n_threads_) * grid.nControls());
    for (int b = 0; b < 2; ++b) {
      // Padding: the kernel's last vector of the last row reads past the row.
      j_copy_[b].assign(static_cast<size_t>(grid.nStates()) + 4 * kMaxStencilLanes, kInfeasibleCost);
      row_feasible_[b].assign(2 * static_cast<size_t>(grid.nVSoc()), 0);
    }
  }

  Backend backend() const override { return Backend::kCpuParallel; }

  // One parallel region per solve and one barrier per step: the work items of step k are the transition
  // rows of step k-1 (first, so they are handed out first) and the (v, xi) pairs of step k's box, which
  // read the rows of step k built during step k+1. Steps with the same limits (same grade, speed limits and end
  // feature: most of a corridor) share one table, kept from solve to solve; a row is built the first time
  // a box asks for its speed.
  void solveInto(const HorizonProblem& p, Policy* out) override {
    checkProblem(grid_, p);
    out->resize(p.grid, p.n_steps);
    initTerminal(p, out);
    const GridSpec& g = grid_;
    const float* terminal = out->cost_to_go.data() + static_cast<size_t>(p.n_steps) * g.nStates();
    for (int pair = 0; pair < g.nVSoc(); ++pair) keepLayer(p.n_steps, pair, terminal + pair * g.n_t);
    for (int k = 0; k < p.n_steps; ++k) lims_[k] = stepLimits(p, k);
    reachBoxes(p, vp_, reachableOnly(), &reach_);
    assignTables(p.n_steps);
    problem_ = &p;
    const int n_last = p.n_steps - 1;
#pragma omp parallel num_threads(n_threads_) if (parallel_)
    {
#pragma omp for schedule(dynamic, 1)
      for (int iv = 0; iv < g.n_v; ++iv) ensureRow(n_last, iv);
      for (int k = n_last; k >= 0; --k) {
        // The pairs outside the box (kInfeasibleCost rows, cheap) in equal shares without a barrier, then
        // the rows of step k-1 and the box's pairs one at a time.
        const ReachBox& box = reach_[k];
        const int n_is = std::max(0, box.is_hi - box.is_lo + 1);
        const int n_box = std::max(0, box.iv_hi - box.iv_lo + 1) * n_is;
#pragma omp for schedule(static) nowait
        for (int pair = 0; pair < g.nVSoc(); ++pair) {
          if (!box.hasPair(pair / g.n_soc, pair % g.n_soc)) clearPair(k, pair, out);
        }
        const int n_rows = k > 0 ? g.n_v : 0;
#pragma omp for schedule(dynamic, 1)
        for (int w = 0; w < n_rows + n_box; ++w) {
          if (w < n_rows) {
            ensureRow(k - 1, w);
          } else {
            const int b = w - n_rows;
            relaxPair(k, (box.iv_lo + b / n_is) * g.n_soc + box.is_lo + b % n_is, step_table_[k], out);
          }
        }
      }
    }
    finishPolicy(p, vp_, out);
  }

 private:
  // Kernel 1 of one step: the transition table, and per v the ascending list of its feasible controls (the
  // pruning, typically 15 % of them) with the slot of each one's battery power (controls that draw the
  // same power, i.e. the same T_bsg and gear, share one battery-current evaluation per SoC node), and the
  // listed controls' fields as structure of arrays for the SIMD kernels (dp/time_stencil.hpp).
  struct StepTable {
    std::vector<Transition> table;   // (v, control)
    std::vector<std::int16_t> list;  // per v: feasible controls, ascending
    std::vector<float> power;        // per v: distinct battery powers
    std::vector<int> n_listed, n_slots;
    // Per v and listed control (kMaxStencilLanes of padding at the end: the kernels read whole vectors).
    std::vector<float> dt_s, fv, ft, stage;
    std::vector<std::int32_t> slot, row_v0, row_v1, shift, d1, l_end, stops;
    void resize(const GridSpec& g) {
      const size_t n = static_cast<size_t>(g.n_v) * g.nControls();
      const size_t padded_n = n + kMaxStencilLanes;
      table.resize(n);
      list.resize(padded_n);
      power.resize(n);
      n_listed.resize(g.n_v);
      n_slots.resize(g.n_v);
      for (auto* v : {&dt_s, &fv, &ft, &stage}) v->assign(padded_n, 0.0f);
      for (auto* v : {&slot, &row_v0, &row_v1, &shift, &d1, &l_end, &stops}) v->assign(padded_n, 0);
    }
    ControlList controls(const GridSpec& g, int iv) const {
      const size_t b = static_cast<size_t>(iv) * g.nControls();
      return ControlList{dt_s.data() + b,   slot.data() + b,  row_v0.data() + b, row_v1.data() + b,
                         fv.data() + b,     ft.data() + b,    stage.data() + b,  shift.data() + b,
                         d1.data() + b,     l_end.data() + b, stops.data() + b,  list.data() + b,
                         n_listed[iv]};
    }
  };

  // Per-thread scratch blocks are padded to whole 256-byte units so that two threads never write the same
  // cache line (false sharing on the running minimum halved the speed of two threads).
  static size_t padded(int n) { return (static_cast<size_t>(n) + 63) / 64 * 64 + 64; }

  // The transition table of one set of step limits, its rows built on demand.
  // The battery currents depend on the pair only through (v's power slots, SoC node): kept with the table.
  struct CachedTable {
    StepTable table;
    std::vector<std::vector<float>> cur;         // per v: per SoC node, the current of each power slot
    std::vector<std::vector<std::int32_t>> ok;   // per v: likewise, 1 within the current limits
    std::vector<std::uint8_t> cur_done;          // per (v, xi)
  };

  // step_table_[k] for every step: the kept table of its limits (dp/table_slots.hpp), and build_ the rows
  // that step k builds into it; assigned in the order the steps are solved, so that a row which two steps of
  // one table need is built for the first of them.
  void assignTables(int n_steps) {
    slots_.begin();
    step_table_.assign(n_steps, nullptr);
    build_.resize(static_cast<size_t>(n_steps) * grid_.n_v);
    for (int k = n_steps - 1; k >= 0; --k) {
      const int slot = slots_.assign(lims_[k], reach_[k], build_.data() + static_cast<size_t>(k) * grid_.n_v);
      std::unique_ptr<CachedTable>& c = cache_[slot];
      if (!c) {
        c = std::make_unique<CachedTable>();
        c->table.resize(grid_);
        c->cur.resize(grid_.n_v);
        c->ok.resize(grid_.n_v);
        c->cur_done.assign(grid_.nVSoc(), 0);
      }
      step_table_[k] = c.get();
    }
  }

  // Row iv of step k's table where step k builds it (one work item per row: no two threads build the same
  // row, and no thread reads a row before the barrier after it was built).
  void ensureRow(int k, int iv) {
    if (!build_[static_cast<size_t>(k) * grid_.n_v + iv]) return;
    CachedTable* c = step_table_[k];
    buildRow(lims_[k], iv, &c->table);
    const size_t n = static_cast<size_t>(grid_.n_soc) * c->table.n_slots[iv] + kMaxStencilLanes;
    c->cur[iv].assign(n, 0.0f);
    c->ok[iv].assign(n, 0);
    std::fill_n(c->cur_done.begin() + static_cast<std::ptrdiff_t>(iv) * grid_.n_soc, grid_.n_soc, 0);
  }

  void buildRow(const StepLimits& lim, int iv, StepTable* t) {
    const GridSpec& g = grid_;
    const int nc = g.nControls();
    const size_t base = static_cast<size_t>(iv) * nc;
    Transition* row = t->table.data() + base;
    float* power = t->power.data() + base;
    int n = 0, n_slots = 0;
    for (int c = 0; c < nc; ++c) {
      row[c] = evalTransition(vp_, g, lim, g.v(iv), g.tEng(c / g.n_tb), g.tBsg(c % g.n_tb));
      const Transition& tr = row[c];
      if (!tr.feasible) continue;
      int sl = 0;
      while (sl < n_slots && power[sl] != tr.bat_power_w) ++sl;
      if (sl == n_slots) power[n_slots++] = tr.bat_power_w;
      const size_t i = base + n++;
      t->list[i] = static_cast<std::int16_t>(c);
      t->slot[i] = sl;
      t->dt_s[i] = tr.dt_s;
      t->row_v0[i] = tr.iv_next * g.n_soc;
      t->row_v1[i] = (tr.fv_next > 0.0f ? tr.iv_next + 1 : tr.iv_next) * g.n_soc;
      t->fv[i] = tr.fv_next;
      t->ft[i] = tr.ft_shift;
      t->stage[i] = tr.stage_cost;
      t->shift[i] = tr.it_shift;
      t->d1[i] = tr.ft_shift > 0.0f ? 1 : 0;
      t->l_end[i] = g.n_t - tr.it_shift - t->d1[i];  // arrivals within t_f
      t->stops[i] = tr.stops;
    }
    // The vector tail past the last listed control gathers slot 0.
    std::fill(t->slot.begin() + static_cast<std::ptrdiff_t>(base + n),
              t->slot.begin() + static_cast<std::ptrdiff_t>(base + n + kMaxStencilLanes), 0);
    t->n_listed[iv] = n;
    t->n_slots[iv] = n_slots;
  }

  // The padded copy of J_k's row of one pair and its bits (read by step k-1's stencils).
  void keepLayer(int k, int pair, const float* j) {
    const int n_t = grid_.n_t;
    std::copy(j, j + n_t, j_copy_[k % 2].data() + static_cast<size_t>(pair) * n_t);
    rowBits(j, n_t, row_feasible_[k % 2].data() + 2 * static_cast<size_t>(pair));
  }

  // J_k and mu_k of a pair outside the step's box: kInfeasibleCost and kNoControl (relaxPair's values there,
  // without its per-node work: most pairs of a step are outside).
  void clearPair(int k, int pair, Policy* out) {
    const GridSpec& g = grid_;
    const size_t at = static_cast<size_t>(k) * g.nStates() + static_cast<size_t>(pair) * g.n_t;
    std::fill_n(out->cost_to_go.data() + at, g.n_t, kInfeasibleCost);
    std::fill_n(out->control.data() + at, g.n_t, static_cast<std::int16_t>(kNoControl));
    std::fill_n(j_copy_[k % 2].data() + static_cast<size_t>(pair) * g.n_t, g.n_t, kInfeasibleCost);
    row_feasible_[k % 2][2 * static_cast<size_t>(pair)] = 0;  // rowBits of kInfeasibleCost: neither
    row_feasible_[k % 2][2 * static_cast<size_t>(pair) + 1] = 0;
  }

  // J_k and mu_k of one (v, xi) pair of the step's box over its time nodes (kInfeasibleCost elsewhere).
  void relaxPair(int k, int pair, CachedTable* c, Policy* out) {
    const GridSpec& g = grid_;
    const int ns = g.nStates();
    const int nc = g.nControls();
    const StepTable& t = c->table;
    const int tid = omp_get_thread_num();
    float* best = scratch_.data() + static_cast<size_t>(tid) * stride_;
    std::int32_t* best_c = scratch_c_.data() + static_cast<size_t>(tid) * stride_c_;
    const size_t cell_base = static_cast<size_t>(tid) * (nc + kMaxStencilLanes);
    const SocCells cells{cell_soc_.data() + cell_base, cell_isoc_.data() + cell_base, cell_fs_.data() + cell_base,
                         cell_ok_.data() + cell_base};

    const int iv = pair / g.n_soc, isoc = pair % g.n_soc;
    const float soc = g.soc(isoc);
    const ReachBox& box = reach_[k];
    for (int it = 0; it < g.n_t + kMaxStencilLanes; ++it) {
      best[it] = kInfeasibleCost;
      best_c[it] = kNoControl;
    }
    const int n_slots = t.n_slots[iv];
    float* cur = c->cur[iv].data() + static_cast<size_t>(isoc) * n_slots;
    std::int32_t* cur_ok = c->ok[iv].data() + static_cast<size_t>(isoc) * n_slots;
    if (!c->cur_done[pair]) {  // one work item per pair and step: no other thread writes these
      const float* power = t.power.data() + static_cast<size_t>(iv) * nc;
      for (int sl = 0; sl < n_slots; ++sl) cur_ok[sl] = socCurrent(vp_, soc, power[sl], &cur[sl]) ? 1 : 0;
      c->cur_done[pair] = 1;
    }
    const ControlList list = t.controls(g, iv);
    socCells(vp_, g, soc, lims_[k].snap, cur, cur_ok, list, cells);
    const float* windows = problem_->signalWindows(k);
    relaxStencils(j_copy_[(k + 1) % 2].data(), row_feasible_[(k + 1) % 2].data(), g, windows, list, cells,
                  box.it_lo, box.it_hi + 1, best, best_c);
    if (windows) relaxStops(k, t, iv, cells, out, best, best_c);
    float* j = out->cost_to_go.data() + static_cast<size_t>(k) * ns + g.stateIndex(iv, isoc, 0);
    std::int16_t* mu = out->control.data() + static_cast<size_t>(k) * ns + g.stateIndex(iv, isoc, 0);
    for (int it = 0; it < g.n_t; ++it) {
      j[it] = best[it];
      mu[it] = static_cast<std::int16_t>(best_c[it]);
    }
    keepLayer(k, pair, j);
  }

  // At a signal, the controls that stop at the line (v_{k+1} == 0: wait for the green), after the kernel's
  // moving controls: merged as (cost, control index) pairs, so that J and mu are those of one ascending scan.
  void relaxStops(int k, const StepTable& t, int iv, const SocCells& cells, const Policy* out, float* best,
                  std::int32_t* best_c) {
    const GridSpec& g = grid_;
    const size_t base = static_cast<size_t>(iv) * g.nControls();
    SignalStop* stops = stops_.data() + static_cast<size_t>(omp_get_thread_num()) * g.nControls();
    int n = 0;
    for (int i = 0; i < t.n_listed[iv]; ++i) {
      if (!cells.ok[i] || !t.stops[base + i]) continue;
      float i_aux = 0.0f;
      if (!auxCurrent(vp_, cells.soc_next[i], &i_aux)) continue;
      const Transition& tr = t.table[base + t.list[base + i]];
      stops[n++] = SignalStop{tr.stage_cost, tr.it_shift, tr.ft_shift, cells.soc_next[i], i_aux, t.list[base + i]};
    }
    const float* j_next = out->cost_to_go.data() + static_cast<size_t>(k + 1) * g.nStates();
    relaxSignalStops(j_next, vp_, g, lims_[k].gamma, lims_[k].snap, problem_->signalWindows(k), stops, n,
                     reach_[k].it_lo, reach_[k].it_hi + 1, best, best_c);
  }

  GridSpec grid_;
  model::VehicleParams vp_;
  static constexpr int kKeptTables = 32;  // tables kept at least (~2 MB each on the paper grid)
  TableSlots slots_;
  std::vector<std::unique_ptr<CachedTable>> cache_;  // by slot, made when first used
  std::vector<CachedTable*> step_table_;             // per step of the solve
  std::vector<std::uint8_t> build_;                  // per step and speed: 1 where the step builds the row
  std::vector<StepLimits> lims_;                     // per step
  std::vector<ReachBox> reach_;                      // per step: the nodes solved (reach.hpp)
  const HorizonProblem* problem_ = nullptr;  // the problem being solved (its green windows)
  int n_threads_;
  bool parallel_;               // grids too small to pay for a barrier per step run on one thread
  size_t stride_, stride_c_;
  std::vector<float> scratch_;           // per thread: running minimum
  std::vector<std::int32_t> scratch_c_;  // per thread: running argmin
  std::vector<float> cell_soc_, cell_fs_;  // per thread and listed control: socCells' output
  std::vector<SignalStop> stops_;          // per thread: a pair's controls that stop at a signal
  std::vector<std::int32_t> cell_isoc_, cell_ok_;
  std::vector<float> j_copy_[2];            // J of steps of even / odd index, padded for the kernel
  std::vector<std::uint64_t> row_feasible_[2];  // per (v, xi) row of j_copy_: its rowBits
};

}  // namespace

std::unique_ptr<DpSolver> makeCpuParallelSolver(const GridSpec& grid, const model::VehicleParams& vp) {
  return std::make_unique<CpuParallelSolver>(grid, vp);
}

}  // namespace eco::dp
