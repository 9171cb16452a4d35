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
// (simulateHorizon); a caller must check it before using the policy (never a silent zero). first_command is
// that simulation's first step, controlAt(p, policy, vp, 0, p.initial), set by every backend.
//
// Tables held. By default the Policy holds every layer. A caller that reads only the status and the first
// command (the MPC) can tell the solver so (DpSolver::setKeepTables(false)); a backend that would have to
// copy the tables (cuda) then leaves out the control table and all cost-to-go layers but at most one
// (DpSolver::setHostLayer), and costAt / controlsAt throw for what it left out.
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

// A control applied at a measured state (policy_use.hpp: controlAt).
struct Command {
  bool feasible = false;  // false: no control keeps the state feasible (the caller falls back)
  int control = -1;       // control index ie * n_tb + ib, -1 when none
  float t_eng_nm = 0.0f;  // engine torque command (below closed throttle: fuel cut + brakes)
  float t_bsg_nm = 0.0f;
  float expected_cost = 0.0f;  // F of the chosen control
};

struct Policy {
  GridSpec grid;
  int n_steps = 0;
  std::vector<float> cost_to_go;      // (n_steps + 1) * n_states
  std::vector<std::int16_t> control;  // n_steps * n_states
  SolveStatus status = SolveStatus::kInfeasible;
  bool feasible = false;      // status == kOk
  float initial_cost = 0.0f;  // F of the control chosen at the initial state (controlAt)
  std::string violation;      // kInfeasible: what the forward simulation broke first (simulateHorizon)
  Command first_command;      // the command at the initial state (not feasible when kInitialOutOfGrid)

  bool full_tables = true;  // false: no control table, cost-to-go of position cost_layer only
  int cost_layer = -1;      // with !full_tables: the one position whose J is held (-1: none)

  // Sizes the tables for grid g and n steps, all layers (keeps capacity: no reallocation when reused).
  void resize(const GridSpec& g, int n);
  // Sizes for the summary only: the J of position `layer` (-1: none), no control table.
  void resizeOneLayer(const GridSpec& g, int n, int layer);
  // J_k and mu_k; throw std::out_of_range naming k when the layer is not held.
  const float* costAt(int k) const;
  const std::int16_t* controlsAt(int k) const;
};

}  // namespace eco::dp
