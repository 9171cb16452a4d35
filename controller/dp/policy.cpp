#include "dp/policy.hpp"

#include <stdexcept>
#include <string>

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
  full_tables = true;
  cost_layer = -1;
  const size_t ns = static_cast<size_t>(g.nStates());
  cost_to_go.resize((static_cast<size_t>(n) + 1) * ns);
  control.resize(static_cast<size_t>(n) * ns);
}

void Policy::resizeOneLayer(const GridSpec& g, int n, int layer) {
  grid = g;
  n_steps = n;
  full_tables = false;
  cost_layer = layer;
  cost_to_go.resize(layer >= 0 ? static_cast<size_t>(g.nStates()) : 0);
  control.clear();
}

namespace {

[[noreturn]] void notHeld(const char* table, int k, const Policy& p) {
  throw std::out_of_range(std::string("Policy::") + table + "(" + std::to_string(k) + "): " +
                          (p.full_tables ? "outside the " + std::to_string(p.n_steps) + " steps"
                                         : "not held (the solver kept only the summary" +
                                               (p.cost_layer >= 0 ? " and J at position " + std::to_string(p.cost_layer)
                                                                  : std::string()) +
                                               ": DpSolver::setKeepTables(false))"));
}

}  // namespace

const float* Policy::costAt(int k) const {
  if (full_tables && k >= 0 && k <= n_steps) return cost_to_go.data() + static_cast<size_t>(k) * grid.nStates();
  if (!full_tables && k >= 0 && k == cost_layer) return cost_to_go.data();
  notHeld("costAt", k, *this);
}

const std::int16_t* Policy::controlsAt(int k) const {
  if (full_tables && k >= 0 && k < n_steps) return control.data() + static_cast<size_t>(k) * grid.nStates();
  notHeld("controlsAt", k, *this);
}

}  // namespace eco::dp
