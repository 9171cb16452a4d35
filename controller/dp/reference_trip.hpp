#pragma once
// The reference trip: the schedule of an ordinary driver through the same signals, the time dp-mpc's default
// prices against (docs/CONTROLLER.md, "The time price").
//
// The driver does not anticipate the signals. It accelerates as SUMO's EIDM does on a free road,
//
//   a = a_max (1 - (v / v_lim)^delta)        (a_max 2.6 m/s^2, delta 4: SUMO's passenger car)
//
// its acceleration rising at most at EIDM's jerk limit (3 m/s^3: the baseline's first second from rest),
// brakes to meet a lower limit at its start and to stop at a stop sign (stands 2.2 s, 1 m before the line as SUMO's
// cars do, then drives on to it), and at a signal that is not
// green stops at the line wherever it can do so at the yellow rule's deceleration (4.5 m/s^2, SUMO's driver and
// the forecast's rule): a signal that turns yellow nearer than v^2 / (2 x 4.5 m/s^2) is crossed, one further
// away stopped for until its next green. Those are the rules that set the baseline's time with no traffic: its
// stops at the reds it meets (mixed: it reaches TL01 0.1 s too late for the yellow and waits a cycle there).
//
// Integrated at step_s along the route's stations, each feature at its real line (line_m) where given. Greens
// are the CorridorSignal windows (green alone: the forecast at rest has no permissive yellow), open from
// known_until_s on.
#include <vector>

#include "dp/corridor_dp.hpp"
#include "route/route.hpp"

namespace eco::dp {

// The default tolerance of the reference trip: past its trip times 1.05 the corridor DP prices each second late.
// dp-mpc keeps the baseline's time within +-5 % with it; the late cost at the reference's arrival itself hurried
// the car where it arrives a few seconds later than the baseline (urban 20.0 %, smoke 16.9 % saving against
// 21.8 %, 19.4 % at 5 %; docs/CONTROLLER.md, "The time price").
constexpr double kDefaultReferenceTolerance = 0.05;

struct ReferenceDriver {
  double accel_max_mps2 = 2.6;     // SUMO's passenger car `accel`
  double accel_exponent = 4.0;     // IDM's delta
  double jerk_max_mps3 = 3.0;      // the acceleration rises at most this fast (EIDM's jerkmax: its start from rest)
  double stop_decel_mps2 = 4.5;    // stops for a non-green where it can at this (SUMO's `decel`, the yellow rule)
  double brake_mps2 = 3.0;         // brakes for a line or a lower limit from this far (v^2 / (2 brake)) on
  double stop_sign_wait_s = 2.2;   // stands this long at a stop sign (with the gap: what SUMO's car loses creeping)
  double line_gap_m = 1.0;         // stops this far before a line (SUMO's stop line gap)
  double step_s = 0.1;             // integration step (SUMO's)
};

struct ReferenceTrip {
  double arrival_s = 0.0;  // absolute
  // Every signal it met was known there: none counted open beyond its known_until_s (an actuated signal beyond
  // t_f, one SUMO did not report). A trip that was not is early by the waits it did not know of.
  bool known = true;
};

// The reference driver's trip from (station, v_mps, t_s) to the route's end. line_m: per station the real
// position of its feature's line, < 0 (or an empty vector): the station's own. Throws std::invalid_argument for a
// station outside the route, a line_m of another size or a driver whose values are not positive;
// std::runtime_error naming the route when the trip does not end within a day of t_s.
ReferenceTrip referenceTrip(const route::Route& route, const std::vector<double>& line_m, int station, float v_mps,
                            double t_s, const std::vector<CorridorSignal>& signals, const ReferenceDriver& driver = {});

}  // namespace eco::dp
