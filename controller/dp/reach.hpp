#pragma once
// The nodes of a horizon that its answer depends on. The MPC reads one thing of a solve: the first command,
// from the forward simulation of the policy from the measured state (policy_use.hpp), which reads J_{k+1}
// around the continuous states the car can reach. J_k at a node in turn reads J_{k+1} around the states its
// transitions reach. So J_k is needed only in the closure of the measured state under the transitions,
// rounded out to the nodes that interpolation reads, and everything else (a speed the car cannot reach in
// k steps at a_max / a_min, an arrival later than the slowest speed allowed) is work for nothing: at the
// paper grid, with a 4 m/s floor between stop lines and t_f = 80 s, most of the time axis of the early
// steps, and a SoC further than the battery's current limits move it. The bounds are the transitions' own
// hard limits (acceleration, speed limits, the floor, stops only at stop lines, a signal's departure at a
// green start, the pack's current limits), so they hold for every control; J and mu inside are those of
// the whole grid, to the bit (tests/unit/test_dp_reach.cpp).
//
// Per position k the box is a range of nodes on each axis. A CPU solver whose caller keeps no tables
// (DpSolver::setKeepTables(false), no host layer) solves only the boxes and leaves J = kInfeasibleCost and
// mu = kNoControl outside them.
#include <vector>

#include "dp/horizon_problem.hpp"
#include "model/hd.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

// Nodes solved at position k: speed nodes iv_lo .. iv_hi, SoC nodes is_lo .. is_hi and time nodes it_lo ..
// it_hi, inclusive (empty where lo > hi). Plain ints, so a backend can copy the boxes to the device as bytes.
struct ReachBox {
  int iv_lo, iv_hi, is_lo, is_hi, it_lo, it_hi;
  ECO_HD bool hasSpeed(int iv) const { return iv >= iv_lo && iv <= iv_hi; }
  ECO_HD bool hasPair(int iv, int isoc) const { return hasSpeed(iv) && isoc >= is_lo && isoc <= is_hi; }
  ECO_HD bool hasTime(int it) const { return it >= it_lo && it <= it_hi; }
  ECO_HD bool contains(int iv, int isoc, int it) const { return hasPair(iv, isoc) && hasTime(it); }
};

// The box of every position k = 0 .. p.n_steps - 1 (out is resized); the whole grid at each unless
// reachable_only.
void reachBoxes(const HorizonProblem& p, const model::VehicleParams& vp, bool reachable_only,
                std::vector<ReachBox>* out);

}  // namespace eco::dp
