// cpu-serial: the paper's serial architecture (Fig. "Serial DP"), the reference every backend must match.
// Per step, the 5-deep nested loop v -> T_eng -> T_bsg (powertrain model: dv, dt, P_bat, stage cost) ->
// xi (battery model: dxi at each SoC node) -> t (time update, interpolation of J_{k+1}, argmin).
// Break conditions: an infeasible (v, u) skips its SoC and time loops, an infeasible SoC transition skips
// its time loop, and the time loop stops at the first node whose arrival lies beyond t_f (every later
// node arrives later still). Each state sees the controls in ascending index order (strict <: ties keep
// the lowest index). J_k = best. Without tables kept, only the nodes of reach.hpp's boxes.
#include <algorithm>
#include <vector>

#include "dp/cpu_backends.hpp"
#include "dp/reach.hpp"
#include "dp/solver_common.hpp"

namespace eco::dp {

namespace {

class CpuSerialSolver final : public DpSolver {
 public:
  CpuSerialSolver(const GridSpec& grid, const model::VehicleParams& vp)
      : grid_(grid), vp_(vp) {}

  Backend backend() const override { return Backend::kCpuSerial; }

  void solveInto(const HorizonProblem& p, Policy* out) override {
    checkProblem(grid_, p);
    out->resize(p.grid, p.n_steps);
    initTerminal(p, out);
    const GridSpec& g = grid_;
    const int ns = g.nStates();
    reachBoxes(p, vp_, reachableOnly(), &reach_);
    for (int k = p.n_steps - 1; k >= 0; --k) {
      const float* j_next = out->cost_to_go.data() + static_cast<size_t>(k + 1) * ns;
      float* j = out->cost_to_go.data() + static_cast<size_t>(k) * ns;
      std::int16_t* mu = out->control.data() + static_cast<size_t>(k) * ns;
      for (int s = 0; s < ns; ++s) {
        j[s] = kInfeasibleCost;
        mu[s] = kNoControl;
      }
      const StepLimits lim = stepLimits(p, k);
      const float* windows = p.signalWindows(k);
      const ReachBox& box = reach_[k];
      for (int iv = box.iv_lo; iv <= box.iv_hi; ++iv) {
        for (int ie = 0; ie < g.n_te; ++ie) {
          for (int ib = 0; ib < g.n_tb; ++ib) {
            const Transition tr = evalTransition(vp_, g, lim, g.v(iv), g.tEng(ie), g.tBsg(ib));
            if (!tr.feasible) continue;
            const auto c = static_cast<std::int16_t>(ie * g.n_tb + ib);
            for (int isoc = box.is_lo; isoc <= box.is_hi; ++isoc) {
              float soc_next = 0.0f;
              AxisPos ps;
              if (!socTransition(vp_, g, g.soc(isoc), tr.bat_power_w, tr.dt_s, lim.snap, &soc_next, &ps)) continue;
              const CellRows rows = cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f);
              const bool stop_at_signal = windows && tr.stops;
              float i_aux = 0.0f;
              if (stop_at_signal && !auxCurrent(vp_, soc_next, &i_aux)) continue;
              // Moving on: the last node whose arrival stays within t_f (break condition on t).
              const int it_beyond_tf = g.n_t - tr.it_shift - (tr.ft_shift > 0.0f ? 1 : 0);
              const int it_end = std::min(box.it_hi + 1, stop_at_signal ? g.n_t : it_beyond_tf);
              for (int it = box.it_lo; it < it_end; ++it) {
                const float f = stop_at_signal
                                    ? signalStopCandidate(j_next, vp_, g, lim, windows, tr, soc_next, i_aux, it)
                                    : moveCandidate(j_next, g, tr, rows, it, windows);
                const int s = g.stateIndex(iv, isoc, it);
                if (f < j[s]) {
                  j[s] = f;
                  mu[s] = c;
                }
              }
            }
          }
        }
      }
    }
    finishPolicy(p, vp_, out);
  }

 private:
  GridSpec grid_;
  model::VehicleParams vp_;
  std::vector<ReachBox> reach_;  // per step: the nodes solved (reach.hpp)
};

}  // namespace

std::unique_ptr<DpSolver> makeCpuSerialSolver(const GridSpec& grid, const model::VehicleParams& vp) {
  return std::make_unique<CpuSerialSolver>(grid, vp);
}

}  // namespace eco::dp
