#pragma once
// The leader as a constraint of the horizon problem (docs/CONTROLLER.md, "Following a leader"). With t_L(y)
// the time the predicted leader's rear reaches y (LeaderPrediction::timeAt; before now for a y it has passed),
// s_0 the standstill gap and T the time headway (T_h, or recovering towards it after a cut-in: FollowRule),
// the car's front may
//   pass x moving no earlier than   t_L(x + s_0) + T   (IDM-like safe following on the leader's time axis)
//   stand at x no earlier than      t_L(x + s_0)
// The DP checks a window at a position's arrival when the car moves through it, and only the departure when
// it stops there; so position k (x_k ahead of the car's front) gets the window [W_k, inf) with
//   W_k = max(t_L(x_k + s_0) + T_h,  t_L(x_k + dd + s_0) - dd / v_top),
// the second term keeping any arrival at position k+1 (at most v_top = the speed grid's top over dd after
// leaving k), a stop included, at or after the time standing there is admissible. Expressed with the
// problem's own fields, so that every backend solves it unchanged: at a signal position the green windows
// are cut to [W_k, inf); a position without a stop line where W_k is later than the car could get there (at a_max
// from its speed, up to the horizon's fastest limit) becomes a stop line whose only window
// is [W_k, inf), so that the DP may stop there and wait for the leader (its stop-and-wait is at lines only),
// with the route's minimum speed (the car may follow a slow queue). A stop sign is left as it is. A leader
// that stays within the horizon beyond its time axis leaves it infeasible: the caller relaxes.
#include "dp/horizon_problem.hpp"
#include "mpc/leader_prediction.hpp"
#include "route/route.hpp"

namespace eco::mpc {

struct FollowRule {
  // SUMO's EIDM ego follows at s* = minGap (2.5 m) + v tau (1 s) + ...; 4 m and 1.5 s used 3.6 % more fuel on
  // urban's medium traffic at the same travel time (docs/CONTROLLER.md, "Following a leader").
  double standstill_gap_m = 3.0;  // s_0
  double time_headway_s = 1.0;    // T_h
  // A car that cuts in leaves a headway h_0 = (gap - s_0) / v_L short of T_h. The headway then recovers
  // instead of being restored at once (at once: braking 15.4 -> 11.2 m/s for a car 1.5 m/s faster, 15.8 m ahead):
  //   T(t_L) = T_0 + (T_h - T_0) clamp(t_L / recovery_s, 0, 1),   T_0 = clamp(h_0, min_headway_s, T_h)
  // on the leader's time axis t_L, so the car never closes in below h_0 (nor below min_headway_s).
  double min_headway_s = 0.5;
  double headway_recovery_s = 5.0;

  // The headway at the leader's time t_l_s for a measured headway h_0_s (+inf: none short of T_h).
  double headway_s(double h_0_s, double t_l_s) const;
  // h_0 of a leader gap_m ahead at speed_mps (+inf for a standing leader: its gap is s_0's alone).
  double measuredHeadway_s(double gap_m, double speed_mps) const;
};

// The platoon's pace. Behind a leader the horizon's terminal value is the open road's (the corridor DP's, a
// free-road schedule, is left out there), which prices the horizon's time at the open road's slack pace and
// nothing beyond it: in a platoon the car fell behind its leader by 1-3 s a segment and then missed a green the
// platoon made (urban, medium traffic: 3 of 5 seeds lost a cycle, +8.8 % mean travel time; docs/CONTROLLER.md,
// "Following a leader"). So the terminal cost prices each second by which the car's time gap to a moving leader
// would have grown at the horizon's end:
//   cost_per_s * max(0, t - t_keep),   t_keep = t_L(x_end + s_0) + max(h_0, T_h) + tolerance_s
// with h_0 the measured headway (FollowRule::measuredHeadway_s): the car keeps the gap it has, it is not asked
// to close up on a leader far ahead. A standing leader (h_0 infinite) or one that does not reach the horizon's
// end within its prediction adds nothing. The platoon's greens are at stake only where a signal is near: the cost
// applies while one lies within the horizon or signal_range_m beyond its end (priced everywhere, mixed's 65 mph
// stretches cost 6.8 points of saving at medium density for no green kept; docs/CONTROLLER.md).
struct PaceCost {
  double cost_per_s = 1.0;       // stage-cost units (gamma fuel_g + (1 - gamma) s) per second; 0: off
  double tolerance_s = 1.0;      // the growth of the gap that costs nothing
  double signal_range_m = 200.0;  // beyond the horizon's end
};

// Adds the pace cost to p's terminal cost (built by dp::buildHorizonProblem) for a car whose front is ahead_m
// past horizon position 0; returns whether it applied.
bool addPaceCost(const LeaderPrediction& leader, const FollowRule& rule, const PaceCost& pace, double ahead_m,
                 dp::HorizonProblem* p);

// Applies the constraint to p (built by dp::buildHorizonProblem from `route`) for a car whose front is
// ahead_m metres past horizon position 0 (0 <= ahead_m < dd). Returns the number of positions it constrained.
int applyLeaderConstraint(const LeaderPrediction& leader, const FollowRule& rule, const route::Route& route,
                          double ahead_m, dp::HorizonProblem* p);

// The earliest time (relative to now) the car's front may pass x_m metres ahead of where it is, moving.
double earliestArrival_s(const LeaderPrediction& leader, const FollowRule& rule, double x_m);
// W_k above for the position x_m ahead of the car's front.
double earliestDeparture_s(const LeaderPrediction& leader, const FollowRule& rule, double x_m, double dd_m,
                           double v_top_mps);

}  // namespace eco::mpc
