#include "mpc/lookahead.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/problem_builder.hpp"
#include "dp/transition.hpp"

namespace eco::mpc {

namespace {

dp::GridSpec lookaheadGrid(const dp::GridSpec& h, const LookaheadOptions& o) {
  const float ratio = o.tf_s / h.dt_grid_s;
  const int n_t = static_cast<int>(std::lround(ratio));
  if (o.n_steps < h.n_steps || std::fabs(ratio - static_cast<float>(n_t)) > 1e-3f ||
      o.tf_s - Lookahead::kOpenTail_s < h.tf_s()) {
    throw std::invalid_argument("look-ahead DP: " + std::to_string(o.n_steps) + " steps / " + std::to_string(o.tf_s) +
                                " s must cover the horizon (" + std::to_string(h.n_steps) + " steps, " +
                                std::to_string(h.tf_s()) + " s) on its time step " + std::to_string(h.dt_grid_s) + " s");
  }
  if (!(o.dv_mps > 0.0f) || o.n_soc < 2 || o.n_te < 2 || o.n_tb < 2) {
    throw std::invalid_argument("look-ahead DP: expected dv_mps > 0 and at least 2 nodes of SoC, T_eng, T_bsg");
  }
  dp::GridSpec g = h;
  g.n_steps = o.n_steps;
  g.n_t = n_t;
  g.n_v = static_cast<int>(std::ceil(h.vMax() / o.dv_mps)) + 1;
  g.dv_mps = h.vMax() / static_cast<float>(g.n_v - 1);
  g.n_soc = o.n_soc;
  g.dsoc = (h.socMax() - h.soc0) / static_cast<float>(o.n_soc - 1);
  const float te_max = h.tEng(h.n_te - 1), tb_max = h.tBsg(h.n_tb - 1);
  g.n_te = o.n_te;
  g.dt_eng_nm = (te_max - h.t_eng0_nm) / static_cast<float>(o.n_te - 1);
  g.n_tb = o.n_tb;
  g.dt_bsg_nm = (tb_max - h.t_bsg0_nm) / static_cast<float>(o.n_tb - 1);
  return g;
}

// The two grids span the same speed and SoC range; rounding may put a horizon node a hair outside.
dp::AxisPos onAxis(dp::AxisPos p, int n) {
  if (p.inside) return p;
  p.i = p.i < 0 ? 0 : n - 1;
  p.f = 0.0f;
  p.inside = true;
  return p;
}

}  // namespace

Lookahead::Lookahead(const route::Route& route, const dp::GridSpec& horizon_grid, const model::VehicleParams& vp,
                     const dp::DpSettings& settings, dp::Backend backend, const LookaheadOptions& opt)
    : route_(route),
      grid_(lookaheadGrid(horizon_grid, opt)),
      vp_(vp),
      settings_(settings),
      terminal_(dp::loadOrSolveRouteDp(route, grid_, vp, settings, opt.soc_target, opt.cache_dir,
                                       dp::socPrice(vp, settings, opt.soc_target, opt.soc_correction_efficiency))),
      solver_(dp::makeSolver(backend, grid_, vp)) {
  solver_->setKeepTables(false);
}

void Lookahead::setTerminal(int station, double t_s, const route::SpatForecast& spat, const dp::CarState& x,
                            dp::HorizonProblem* horizon) {
  const dp::GridSpec& h = horizon->grid;
  dp::buildHorizonProblem(route_, station, t_s, spat, terminal_, grid_, settings_, x, &problem_, true);
  solver_->setHostLayer(std::min(horizon->n_steps, problem_.n_steps));  // the only layer read below
  solver_->solveInto(problem_, &policy_);
  // Both windows end at the route's last station when it is near: then the look-ahead's last position is
  // the horizon's, and its cost-to-go there is the route DP again.
  const int n = std::min(horizon->n_steps, problem_.n_steps);
  const float* j = policy_.costAt(n);
  // c_T(v, xi, t) = V_route(v, xi) + [J_look(v, xi*, t) - V_look(v, xi*)] at the measured SoC xi*: the
  // bracket is what the signals beyond the horizon add to the cost-to-go when arriving at time t, the route
  // DP on the horizon's fine SoC axis keeps pricing the SoC (the look-ahead's coarse SoC axis could not:
  // its neutrality band would be half its SoC step wide).
  dp::GridSpec g1 = grid_;
  g1.n_t = 1;  // the route value's (v, xi) rows
  const dp::AxisPos ps = onAxis(dp::axisPos(x.soc, grid_.soc0, grid_.dsoc, grid_.n_soc, dp::kSnapFraction), grid_.n_soc);
  const float* v_look = terminal_.at(station + n);
  for (int iv = 0; iv < h.n_v; ++iv) {
    const dp::AxisPos pv = onAxis(dp::axisPos(h.v(iv), grid_.v0_mps, grid_.dv_mps, grid_.n_v, dp::kSnapFraction), grid_.n_v);
    const float base = dp::bilerp(v_look, dp::cellRows(g1, pv.i, pv.f, ps.i, ps.f), 0);
    const dp::CellRows rows = dp::cellRows(grid_, pv.i, pv.f, ps.i, ps.f);
    for (int it = 0; it < h.n_t; ++it) {
      const float look = dp::bilerp(j, rows, it);
      const bool feasible = look < dp::kFeasibleLimit && base < dp::kFeasibleLimit;
      for (int isoc = 0; isoc < h.n_soc; ++isoc) {
        float& c = horizon->terminal_cost[h.stateIndex(iv, isoc, it)];
        c = feasible && c < dp::kFeasibleLimit ? c + (look - base) : dp::kInfeasibleCost;
      }
    }
  }
}

}  // namespace eco::mpc
