#include "dp/solver_common.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dp/policy_use.hpp"

namespace eco::dp {

void checkProblem(const GridSpec& grid, const HorizonProblem& p) {
  GridSpec a = grid, b = p.grid;
  a.n_steps = 0;
  b.n_steps = 0;
  if (std::memcmp(&a, &b, sizeof(GridSpec)) != 0) {
    throw std::invalid_argument("DP solver built for grid " + describe(grid) + " got a problem on grid " +
                                describe(p.grid));
  }
  if (p.n_steps > grid.n_steps) {
    throw std::invalid_argument("DP solver built for " + std::to_string(grid.n_steps) + " steps got a problem of " +
                                std::to_string(p.n_steps));
  }
  p.validate();
}

void initTerminal(const HorizonProblem& p, Policy* out) {
  std::copy(p.terminal_cost.begin(), p.terminal_cost.end(),
            out->cost_to_go.begin() + static_cast<std::ptrdiff_t>(p.n_steps) * p.grid.nStates());
}

void finishPolicy(const HorizonProblem& p, const model::VehicleParams& vp, Policy* out) {
  const GridSpec& g = p.grid;
  const CarState& x = p.initial;
  const bool in_grid = x.v_mps >= g.v0_mps && x.v_mps <= g.vMax() && x.soc >= g.soc0 && x.soc <= g.socMax();
  if (!in_grid) {
    out->status = SolveStatus::kInitialOutOfGrid;
    out->feasible = false;
    out->initial_cost = kInfeasibleCost;
    return;
  }
  const HorizonTrajectory tr = simulateHorizon(p, *out, vp, x);
  out->feasible = tr.feasible;
  out->status = tr.feasible ? SolveStatus::kOk : SolveStatus::kInfeasible;
  out->initial_cost = tr.points.front().cmd.expected_cost;
  out->violation = tr.violation;
}

}  // namespace eco::dp
