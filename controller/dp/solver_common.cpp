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

ForwardSummary forwardSummary(const HorizonProblem& p, const model::VehicleParams& vp, const Policy& pol) {
  ForwardSummary s{SolveStatus::kInitialOutOfGrid, ForwardViolation::kNone, -1, kNoControl, kInfeasibleCost};
  if (!initialInGrid(p.grid, p.initial)) return s;
  const HorizonTrajectory tr = simulateHorizon(p, pol, vp, p.initial);
  s.status = tr.feasible ? SolveStatus::kOk : SolveStatus::kInfeasible;
  s.violation = tr.cause;
  s.violation_step = static_cast<std::int16_t>(tr.cause_step);
  s.first_control = tr.points.front().cmd.control;
  s.first_cost = tr.points.front().cmd.expected_cost;
  return s;
}

void applyForwardSummary(const ForwardSummary& s, Policy* out) {
  const GridSpec& g = out->grid;
  out->status = s.status;
  out->feasible = s.status == SolveStatus::kOk;
  out->initial_cost = s.first_cost;
  out->violation = violationText(s.violation, s.violation_step);
  Command& c = out->first_command;
  c = Command{};
  c.control = s.first_control;
  c.feasible = s.first_control >= 0;
  if (c.feasible) {
    c.t_eng_nm = g.tEng(s.first_control / g.n_tb);
    c.t_bsg_nm = g.tBsg(s.first_control % g.n_tb);
  }
  c.expected_cost = s.first_cost;
}

void finishPolicy(const HorizonProblem& p, const model::VehicleParams& vp, Policy* out) {
  applyForwardSummary(forwardSummary(p, vp, *out), out);
}

}  // namespace eco::dp
