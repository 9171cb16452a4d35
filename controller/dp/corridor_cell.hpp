#pragma once
// The corridor DP's arithmetic at one (speed, time) node (dp/corridor_dp.hpp), written once as ECO_HD functions:
// CorridorDp::relaxStation on the CPU's cores and the station kernel of gpu/cuda_corridor_dp.cu evaluate these
// very expressions in the same order (host -ffp-contract=off, device -fmad=false), so their J agree to the bit.
//
// Station s, speed node iv, time node it (t = it * dt from the solve's origin), J_{s+1} the next station's layer:
//
//   J_s(iv, it) = min over the timed steps of iv (ascending control index) of
//     moving on:    cost + interpNext(J_{s+1}, cellRows(iv_next, fv_next), it + it_shift, ft_shift)
//                   with the arrival a = dt (it + it_shift) + dt ft_shift inside the time axis, and at a
//                   signal only where a lies in a green window;
//     a stop at a signal's line:
//                   cost + wait cost(dep - a) + interpNext(J_{s+1}, v = 0, axisPos(dep)),
//                   dep = a in green, else the next window's start (none: no candidate),
//
// starting from kInfeasibleCost, a candidate taking the place of the running minimum when it is lower (lowerCost).
// The CPU tries the steps in ascending control index, the device in groups whose minima it then merges: the
// minimum of finite floats is the same in any order but for the sign of a zero, and no candidate is -0 (J at the
// route's end is +0 or more, and every candidate is a sum with a step's positive time cost).
//
// A signal's windows are [start, end) in s from the solve's origin, in double as the forecast gives them (a
// float arrival is compared in double, exactly), sorted and disjoint: their ends ascend, so the first window
// ending after a time is found by bisection from any window before it (windowEndingAfter), and a walk along
// times that never decrease may start each search where the last one ended.
#include <cstdint>
#include <type_traits>

#include "dp/grid.hpp"
#include "dp/transition.hpp"
#include "model/battery.hpp"
#include "route/route.hpp"

namespace eco::dp {

// One transition of the corridor's coarse grid from a speed node with one control, with its cost.
struct CorridorStep {
  float cost;  // gamma * fuel + (1 - gamma) * dt + the SoC price of the battery energy used
  float dt_s;
  float v_next_mps;
  int iv_next;
  float fv_next;
  int it_shift;
  float ft_shift;
  bool feasible;
  bool stops;  // v_next == 0: at a signal's line, the car waits for its next green
};
static_assert(std::is_trivially_copyable<CorridorStep>::value, "CorridorStep is copied to the device as bytes");

// The price of standing at a signal's line: the time and the restart fuel (waitCost) plus the auxiliary load's
// battery energy at the SoC price.
struct CorridorWait {
  float gamma;
  float soc_price;    // stage-cost units per unit of SoC (dp::socPrice)
  float soc_nominal;  // the SoC the battery is priced at
  float i_aux_a;      // battery current of the auxiliary load at soc_nominal
};

ECO_HD float corridorWaitCost(const model::VehicleParams& vp, const CorridorWait& w, float wait_s) {
  const float aux = w.soc_price * (w.soc_nominal - model::socAfter(vp, w.soc_nominal, w.i_aux_a, wait_s));
  return waitCost(vp, w.gamma, wait_s) + aux;
}

// The first of the windows from..n-1 whose end lies after t_s; n when none does.
ECO_HD int windowEndingAfter(const route::GreenWindow* w, int n, int from, double t_s) {
  int lo = from, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (w[mid].end_s <= t_s) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// Whether t_s is green, i the first window ending after it (windowEndingAfter).
ECO_HD bool windowGreen(const route::GreenWindow* w, int n, int i, double t_s) { return i < n && w[i].start_s <= t_s; }

// When a car standing at the line from a_s may leave: a_s in green, else the next window's start; -1 when no
// window ends after a_s. i: the first window ending after a_s.
ECO_HD double windowDeparture_s(const route::GreenWindow* w, int n, int i, double a_s) {
  if (i >= n) return -1.0;
  return w[i].start_s <= a_s ? a_s : w[i].start_s;
}

// The arrival at the step's end from time node it, s from the solve's origin.
ECO_HD float corridorArrival_s(float dt_s, int it, const CorridorStep& st) {
  return dt_s * static_cast<float>(it + st.it_shift) + dt_s * st.ft_shift;
}

// Whether the step's duration fits on a time axis of n_t nodes (axisPos' `inside` of its shift).
ECO_HD bool corridorStepInside(const CorridorStep& st, int n_t) {
  return st.it_shift >= 0 && (st.it_shift < n_t - 1 || (st.it_shift == n_t - 1 && st.ft_shift == 0.0f));
}

// The first time node whose moving arrival lies beyond the axis' last node (the candidates' exclusive end).
ECO_HD int corridorMoveEnd(const CorridorStep& st, int n_t) { return n_t - st.it_shift - (st.ft_shift > 0.0f ? 1 : 0); }

// Moving on from time node it (it < corridorMoveEnd): the step's cost plus J_{s+1} at the arrival.
ECO_HD float corridorMoveCandidate(const float* j_next, const CellRows& rows, const CorridorStep& st, int it) {
  return st.cost + interpNext(j_next, rows, it + st.it_shift, st.ft_shift);
}

// Stopping at a signal's line on arrival at a_s and leaving at departure_s (windowDeparture_s): the step's cost,
// the wait's, and J_{s+1} at rest at the departure; kInfeasibleCost when no green comes or the departure lies
// beyond the time axis.
ECO_HD float corridorStopCandidate(const float* j_next, const model::VehicleParams& vp, const GridSpec& g,
                                   const CorridorWait& w, const CorridorStep& st, float a_s, double departure_s) {
  const float dep = static_cast<float>(departure_s);
  if (dep < 0.0f) return kInfeasibleCost;
  const AxisPos p = axisPos(dep, 0.0f, g.dt_grid_s, g.n_t, kSnapFraction);
  if (!p.inside) return kInfeasibleCost;
  return st.cost + corridorWaitCost(vp, w, dep - a_s) + interpNext(j_next, cellRows(g, 0, 0.0f, 0, 0.0f), p.i, p.f);
}

// The running minimum's update (std::min's: a candidate replaces it only when lower).
ECO_HD float lowerCost(float best, float f) { return f < best ? f : best; }

}  // namespace eco::dp
