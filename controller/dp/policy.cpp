#include "dp/policy.hpp"

namespace eco::dp {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOk:
      return "ok";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kInitialOutOfGrid:
      return "initial state outside the grid";
  }
  return "?";
}

void Policy::resize(const GridSpec& g, int n) {
  grid = g;
  n_steps = n;
  const size_t ns = static_cast<size_t>(g.nStates());
  cost_to_go.resize((static_cast<size_t>(n) + 1) * ns);
  control.resize(static_cast<size_t>(n) * ns);
}

}  // namespace eco::dp
