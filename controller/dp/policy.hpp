#pragma once
// The result of one backward DP recursion (paper eq. 10): the cost-to-go J_k and the optimal control
// mu*_k for every position/step and every state node.
//
//   cost_to_go[k * n_states + state]   J_k, k = 0 .. n_steps (k = n_steps: the terminal cost with the
//                                      position's red-node penalty added). >= kPenalty: penalised (a red
//                                      node weighs in); kInfeasibleCost: no feasible control (transition.hpp).
//   control[k * n_states + state]      argmin control index (ie * n_tb + ib) of step k, k = 0 .. n_steps-1;
//                                      kNoControl (-1) where no control is feasible.
//   state = ((iv * n_soc) + isoc) * n_t + it (grid.hpp).
//
// status tells whether the policy, simulated forward from the measured initial state, meets every constraint
// (simulateHorizon); a caller must check it before using the policy (never a silent zero).
#include <cstdint>
#include <string>
#include <vector>

#include "dp/grid.hpp"

namespace eco::dp {

enum class SolveStatus : std::uint8_t {
  kOk = 0,
  kInfeasible = 1,        // the policy simulated from the initial state breaks a constraint (no feasible plan found)
  kInitialOutOfGrid = 2,  // the measured state lies outside the grid (speed or SoC window)
};
const char* toString(SolveStatus s);

struct Policy {
  GridSpec grid;
  int n_steps = 0;
  std::vector<float> cost_to_go;      // (n_steps + 1) * n_states
  std::vector<std::int16_t> control;  // n_steps * n_states
  SolveStatus status = SolveStatus::kInfeasible;
  bool feasible = false;      // status == kOk
  float initial_cost = 0.0f;  // F of the control chosen at the initial state (controlAt)
  std::string violation;      // kInfeasible: what the forward simulation broke first (simulateHorizon)

  // Sizes the tables for grid g and n steps (keeps capacity: no reallocation when reused).
  void resize(const GridSpec& g, int n);
  const float* costAt(int k) const { return cost_to_go.data() + static_cast<size_t>(k) * grid.nStates(); }
  const std::int16_t* controlsAt(int k) const { return control.data() + static_cast<size_t>(k) * grid.nStates(); }
};

}  // namespace eco::dp
