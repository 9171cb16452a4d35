#pragma once
// The DP's transition and cost arithmetic, written once as ECO_HD functions so that cpu-serial,
// cpu-parallel and the CUDA kernels evaluate the very same code in the very same order.
//
// Backward recursion (paper eq. 10), for step k from position k to k+1, state x = (v_i, xi_j, t_l) and
// control u = (T_eng_e, T_bsg_b):
//
//   F_k(x, u) = c_k(x, u) + J_{k+1}(f_k(x, u)),   J_k(x) = min_u F_k(x, u) + phi_k(x),
//   mu_k(x) = argmin_u F_k(x, u),                  J_N(x) = c_T(v, xi) + phi_N(x)
//
// 1. Kernel 1, per (v, u) (evalTransition): model::spatialStep gives v_{k+1} (eq. 6a), dt = dd / v_bar,
//    fuel and battery power; the stage cost is c = gamma * fuel_g + (1 - gamma) * dt (eq. 1, 7:
//    (gamma * mdot_f + (1 - gamma)) * dt with mdot_f * dt = fuel_g). Constraints checked here:
//    torque limits vs speed (spatialStep), acceleration a in [a_min, a_max] (8d), v_{k+1} within the
//    speed limits of position k+1 (8a) and inside the v grid, v_{k+1} = 0 at a stop sign.
// 2. Per (v, u, xi) (socTransition = socCurrent + socFromCurrent): I_bat from model::batteryCurrent_a at
//    the SoC node, then xi_{k+1} = model::socAfter(xi, I_bat, dt) (eq. 6b); infeasible outside the SoC
//    window (8b) or beyond the current limits.
// 3. Per t (shared by the whole time axis): t_{k+1} = t_l + dt (eq. 6c), i.e. node l + dt / dt_grid; the
//    shift (whole nodes + fraction) is the same for every l, so the interpolation weights in (v, xi, t)
//    are too. J_{k+1} is interpolated trilinearly (interpNext: bilinear in (v, xi) at the two time nodes,
//    then linear in t). Arrival beyond the last time node (t_f): not a candidate.
//
// v -> 0 in the spatial domain. dt = dd / v_bar is singular at rest, so:
//  * a step may end at v = 0 only where the route allows a stop (a signal or a stop sign at position k+1):
//    spatialStep's may_stop flag; a deceleration that would stop the car short of the line is taken as the
//    brakes easing off so that it stops exactly at the line (v_{k+1} = 0 exactly, on node 0, no
//    interpolation in v). Elsewhere a transition that would stop the car is infeasible.
//  * a step never starts and ends at rest (v_bar = 0, spatialStep rejects it); leaving from rest is a
//    normal step (v_bar = v_{k+1} / 2 > 0).
//  * standing at a signal is the paper's time jump (eq. 6c, first case), on continuous time: the car arrives
//    at the stop line at a = t_l + dt and leaves at the start of the next green window (departureTime; at
//    once when it is green), t_{k+1} = that departure, interpolated on the time axis like any other next
//    state. The wait costs (1 - gamma) * wait plus gamma * the engine restart fuel (start-stop: the engine
//    is off while standing), and the auxiliary load drains the battery over the wait. At a stop sign the car
//    touches v = 0 and leaves (no wait).
//
// Signals as exact constraints on the transition, not as penalties on nodes. The paper puts phi = penalty on
// the time nodes in red and interpolates J_{k+1} across them; a linear interpolation with any weight on a
// penalised node then looks infeasible, so each step upstream rounds the green window's end against the
// car by up to a node (measured: greens 10 steps ahead lost by ~20 s, docs/CONTROLLER.md). Here a crossing is
// tested at its continuous arrival time against the forecast's green windows (greenAtTime: up to
// kMaxGreenWindows [start, end) intervals per signal position, relative to t_s), and J_{k+1} at a signal
// position is the cost-to-go from beyond the line, without a penalty.
//
// Infeasible nodes. A node from which no control is feasible holds kInfeasibleCost (a speed above what the
// comfort deceleration can bring down to the next limit, SoC that cannot be held, no time left before
// t_f). Interpolation treats such corners as missing (lerpFeasible): between a feasible and an infeasible
// corner it takes the feasible value when the point lies nearer to it, else the point is infeasible. The
// boundary of the feasible set is so rounded to the nearest node each step, which leaves no drift (a
// plain lerp would shift it by up to a node per step against the car); the forward simulation of the
// policy (policy_use.hpp) then checks every constraint exactly at the continuous states.
//  * Hard: a candidate (x, u) without a defined next state on the grid is not a candidate at all: model
//    infeasible (torque limits, engine speed), acceleration limits, speed limits of the next position on
//    the continuous v_{k+1}, v_{k+1} != 0 at a stop sign, a signal crossed outside its green windows, v or
//    SoC outside the grid, arrival beyond t_f, battery current limits. A state with no candidate gets
//    J = kInfeasibleCost and control kNoControl.
//  * Finite arithmetic throughout (no inf/NaN, which differ across compilers and devices).
#include <math.h>

#include <cstdint>

#include "dp/grid.hpp"
#include "model/battery.hpp"
#include "model/spatial_step.hpp"

namespace eco::dp {

constexpr float kPenalty = 1.0e6f;         // soft penalty (route DP's SoC neutrality); stage costs are O(1)
constexpr float kInfeasibleCost = 1.0e7f;  // J of a state without any candidate control
constexpr float kFeasibleLimit = 0.5f * kInfeasibleCost;  // J below this: a feasible node (penalised or not)
constexpr int kMaxGreenWindows = 16;  // green windows per signal position (the oracle's trip axis / cycle; later: red)
constexpr float kSnapFraction = 1.0e-4f;   // interpolation fractions below this are 0 (no read of that node)
constexpr std::int16_t kNoControl = -1;

// Position kinds (route::Feature as a byte).
constexpr std::uint8_t kEndNone = 0;
constexpr std::uint8_t kEndSignal = 1;
constexpr std::uint8_t kEndStopSign = 2;

// Fractional position on a uniform axis: node i and fraction f in {0} U [snap, 1 - snap]. The second corner
// is i + 1 when f > 0 and i itself when f == 0 (so no neighbour without weight is read). snap is
// kSnapFraction normally; snap = 0.5 is the nearest-neighbour mode (every next state on a node), used by
// the exhaustive-enumeration test.
struct AxisPos {
  int i;
  float f;
  bool inside;  // x within [x0, x0 + (n-1) dx] (after snapping)
};

ECO_HD AxisPos axisPos(float x, float x0, float dx, int n, float snap) {
  AxisPos p;
  const float s = (x - x0) / dx;
  const float fl = floorf(s);
  p.i = static_cast<int>(fl);
  p.f = s - fl;
  if (p.f < snap) {
    p.f = 0.0f;
  } else if (p.f >= 1.0f - snap) {
    p.f = 0.0f;
    p.i += 1;
  }
  p.inside = p.i >= 0 && (p.i < n - 1 || (p.i == n - 1 && p.f == 0.0f));
  return p;
}

// Data of step k that the transition needs (from HorizonProblem's per-step and per-position arrays).
struct StepLimits {
  float grade_rad;       // grade over the step
  float v_min_next_mps;  // speed limits at position k+1
  float v_max_next_mps;
  std::uint8_t end_feature;  // kEndNone / kEndSignal / kEndStopSign at position k+1
  float gamma;
  float accel_min_mps2;
  float accel_max_mps2;
  float snap;  // interpolation snap fraction (axisPos)
};

// The one factory of StepLimits, for every DP (horizon problem, route DP, corridor DP; host and device).
ECO_HD StepLimits makeStepLimits(float grade_rad, float v_min_next_mps, float v_max_next_mps,
                                 std::uint8_t end_feature, float gamma, float accel_min_mps2, float accel_max_mps2,
                                 float snap) {
  StepLimits s;
  s.grade_rad = grade_rad;
  s.v_min_next_mps = v_min_next_mps;
  s.v_max_next_mps = v_max_next_mps;
  s.end_feature = end_feature;
  s.gamma = gamma;
  s.accel_min_mps2 = accel_min_mps2;
  s.accel_max_mps2 = accel_max_mps2;
  s.snap = snap;
  return s;
}

// Step k's limits from a problem's flat arrays (HorizonProblem on the host, its packed copy on the device):
// grade and feature of step k, speed limits of position k+1, and the problem's scalars.
ECO_HD StepLimits stepLimitsAt(const float* grade_rad, const float* v_min_mps, const float* v_max_mps,
                               const std::uint8_t* end_feature, float gamma, float accel_min_mps2,
                               float accel_max_mps2, float snap, int k) {
  return makeStepLimits(grade_rad[k], v_min_mps[k + 1], v_max_mps[k + 1], end_feature[k], gamma, accel_min_mps2,
                        accel_max_mps2, snap);
}

// Kernel-1 result for one (v, T_eng, T_bsg).
struct Transition {
  float stage_cost;   // gamma * fuel_g + (1 - gamma) * dt_s (a red-light wait is added by signalDeparture)
  float dt_s;         // time over the step
  float bat_power_w;  // battery terminal power (> 0 discharge)
  float v_next_mps;
  int iv_next;  // v_{k+1} on the v axis (AxisPos)
  float fv_next;
  int it_shift;  // dt_s / dt_grid_s = it_shift + ft_shift (snapped)
  float ft_shift;
  int feasible;  // 0 / 1
  int stops;     // 1: v_{k+1} == 0 (at a signal: the time jump applies)
};

// *model_step (not null) gets the model's step that the transition was judged on.
ECO_HD Transition evalTransition(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& s, float v_mps,
                                 float t_eng_nm, float t_bsg_nm, model::StepResult* model_step) {
  Transition tr;
  tr.stage_cost = kPenalty;
  tr.dt_s = 0.0f;
  tr.bat_power_w = 0.0f;
  tr.v_next_mps = 0.0f;
  tr.iv_next = 0;
  tr.fv_next = 0.0f;
  tr.it_shift = 0;
  tr.ft_shift = 0.0f;
  tr.feasible = 0;
  tr.stops = 0;
  const bool may_stop = s.end_feature != kEndNone;
  const model::StepResult r = model::spatialStep(vp, v_mps, t_eng_nm, t_bsg_nm, s.grade_rad, g.dd_m, may_stop);
  *model_step = r;
  if (!r.feasible) return tr;
  if (r.accel_mps2 < s.accel_min_mps2 || r.accel_mps2 > s.accel_max_mps2) return tr;
  const bool stops = r.v_next_mps == 0.0f;
  if (s.end_feature == kEndStopSign && !stops) return tr;
  if (r.v_next_mps > s.v_max_next_mps) return tr;
  if (!stops && r.v_next_mps < s.v_min_next_mps) return tr;
  const AxisPos pv = axisPos(r.v_next_mps, g.v0_mps, g.dv_mps, g.n_v, s.snap);
  if (!pv.inside) return tr;
  const AxisPos pt = axisPos(r.dt_s, 0.0f, g.dt_grid_s, g.n_t, s.snap);
  if (!pt.inside) return tr;
  tr.stage_cost = s.gamma * r.fuel_g + (1.0f - s.gamma) * r.dt_s;
  tr.dt_s = r.dt_s;
  tr.bat_power_w = r.bat_power_w;
  tr.v_next_mps = r.v_next_mps;
  tr.iv_next = pv.i;
  tr.fv_next = pv.f;
  tr.it_shift = pt.i;
  tr.ft_shift = pt.f;
  tr.stops = stops ? 1 : 0;
  tr.feasible = 1;
  return tr;
}

ECO_HD Transition evalTransition(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& s, float v_mps,
                                 float t_eng_nm, float t_bsg_nm) {
  model::StepResult r;
  return evalTransition(vp, g, s, v_mps, t_eng_nm, t_bsg_nm, &r);
}

// SoC at the end of the step from SoC soc at its start (eq. 6b), in two halves so that a backend can
// reuse the current of one battery power for every control that draws it (the current depends on the
// control only through P_bat, i.e. through (T_bsg, gear)):
//   socCurrent:     I_bat = model::batteryCurrent_a(soc, P_bat); false beyond the current limits
//   socFromCurrent: xi_{k+1} = model::socAfter(soc, I_bat, dt); false outside the SoC window (8b)
// socTransition = both. *pos gets the position on the SoC axis.
ECO_HD bool socCurrent(const model::VehicleParams& vp, float soc, float bat_power_w, float* i_a) {
  return model::batteryCurrent_a(vp, soc, bat_power_w, i_a);
}

ECO_HD bool socFromCurrent(const model::VehicleParams& vp, const GridSpec& g, float soc, float i_a, float dt_s,
                           float snap, float* soc_next, AxisPos* pos) {
  *soc_next = model::socAfter(vp, soc, i_a, dt_s);
  *pos = axisPos(*soc_next, g.soc0, g.dsoc, g.n_soc, snap);
  return pos->inside;
}

ECO_HD bool socTransition(const model::VehicleParams& vp, const GridSpec& g, float soc, float bat_power_w, float dt_s,
                          float snap, float* soc_next, AxisPos* pos) {
  float i_a = 0.0f;
  if (!socCurrent(vp, soc, bat_power_w, &i_a)) return false;
  return socFromCurrent(vp, g, soc, i_a, dt_s, snap, soc_next, pos);
}

// The four (v, xi) rows of J_{k+1} around the next state; row r holds J at t = 0 .. n_t-1 at offset r.
// A corner without weight repeats its neighbour (r10 = r00 when fv == 0, r01 = r00 when fs == 0).
struct CellRows {
  int r00, r01, r10, r11;
  float fv, fs;
};

ECO_HD CellRows cellRows(const GridSpec& g, int iv, float fv, int isoc, float fs) {
  CellRows c;
  const int iv1 = fv > 0.0f ? iv + 1 : iv;
  const int is1 = fs > 0.0f ? isoc + 1 : isoc;
  c.r00 = (iv * g.n_soc + isoc) * g.n_t;
  c.r01 = (iv * g.n_soc + is1) * g.n_t;
  c.r10 = (iv1 * g.n_soc + isoc) * g.n_t;
  c.r11 = (iv1 * g.n_soc + is1) * g.n_t;
  c.fv = fv;
  c.fs = fs;
  return c;
}

// Linear interpolation that treats an infeasible end (J >= kFeasibleLimit) as missing: both feasible ->
// lerp; one feasible -> its value when f puts the point nearer to it (f <= 0.5 for a, f >= 0.5 for b), else
// kInfeasibleCost; none -> kInfeasibleCost. Written with selects only, so that it vectorizes.
ECO_HD float lerpFeasible(float a, float b, float f) {
  const bool fa = a < kFeasibleLimit;
  const bool fb = b < kFeasibleLimit;
  const float both = a + f * (b - a);
  const float only_a = f <= 0.5f ? a : kInfeasibleCost;
  const float only_b = f >= 0.5f ? b : kInfeasibleCost;
  return fa ? (fb ? both : only_a) : (fb ? only_b : kInfeasibleCost);
}

// Bilinear J_{k+1} in (v, xi) at time node it: over xi, then over v (lerpFeasible).
ECO_HD float bilerp(const float* j_next, const CellRows& c, int it) {
  const float a0 = j_next[c.r00 + it];
  const float a1 = j_next[c.r01 + it];
  const float b0 = j_next[c.r10 + it];
  const float b1 = j_next[c.r11 + it];
  const float a = lerpFeasible(a0, a1, c.fs);
  const float b = lerpFeasible(b0, b1, c.fs);
  return lerpFeasible(a, b, c.fv);
}

// Time interpolation between two bilinear values (the last of the three axes).
ECO_HD float tlerp(float j0, float j1, float ft) { return lerpFeasible(j0, j1, ft); }

// Trilinear J_{k+1} at time position it0 + ft (it0 + 1 is read only when ft > 0).
ECO_HD float interpNext(const float* j_next, const CellRows& c, int it0, float ft) {
  const float j0 = bilerp(j_next, c, it0);
  const float j1 = bilerp(j_next, c, ft > 0.0f ? it0 + 1 : it0);
  return tlerp(j0, j1, ft);
}

// Arrival time (relative to t_s) from time node it with a transition's snapped shift: the one expression
// every backend and the forward simulation use, so that a crossing is judged identically everywhere.
ECO_HD float arrivalTime(const GridSpec& g, int it, int it_shift, float ft_shift) {
  return g.dt_grid_s * (static_cast<float>(it + it_shift) + ft_shift);
}

// Green windows of one signal position: kMaxGreenWindows pairs (start, end) in s relative to t_s, sorted;
// unused pairs hold start = end (never green).
ECO_HD bool greenAtTime(const float* windows, float t_s) {
  bool green = false;
  for (int w = 0; w < kMaxGreenWindows; ++w) green = green || (windows[2 * w] <= t_s && t_s < windows[2 * w + 1]);
  return green;
}

// When a car standing at the line from time a_s may leave: a_s itself in green, else the start of the next
// window; a negative value when no green comes within the forecast.
ECO_HD float departureTime(const float* windows, float a_s) {
  if (greenAtTime(windows, a_s)) return a_s;
  for (int w = 0; w < kMaxGreenWindows; ++w) {
    if (windows[2 * w] > a_s && windows[2 * w] < windows[2 * w + 1]) return windows[2 * w];
  }
  return -1.0f;
}

// Cost of standing wait_s at a signal: time, plus the start-stop restart fuel.
ECO_HD float waitCost(const model::VehicleParams& vp, float gamma, float wait_s) {
  return (1.0f - gamma) * wait_s + gamma * vp.eng_restart_fuel_g;
}

// Battery current of the auxiliary load alone at SoC soc (the wait at a signal), computed once per
// (v, u, xi) for every time node; false where the battery cannot supply it.
ECO_HD bool auxCurrent(const model::VehicleParams& vp, float soc, float* i_aux_a) {
  return model::batteryCurrent_a(vp, soc, vp.aux_power_w, i_aux_a);
}

// Candidates F = c + J_{k+1}(f(x, u)) of the recursion, in the one order of operations every backend uses.
// Backward recursion per state: best starts at kInfeasibleCost, a candidate replaces it when F < best
// (controls tried in ascending index: ties keep the lowest index); J_k = best, and a state whose best is
// still kInfeasibleCost keeps control kNoControl.

// Moving on (no stop at a signal) from time node it: F = stage + trilinear J_{k+1}; kInfeasibleCost beyond
// t_f, or when position k+1 is a signal (windows non-null) that is not green at the arrival time.
ECO_HD float moveCandidate(const float* j_next, const GridSpec& g, const Transition& tr, const CellRows& rows, int it,
                           const float* windows) {
  const int it0 = it + tr.it_shift;
  if (it0 + (tr.ft_shift > 0.0f ? 1 : 0) > g.n_t - 1) return kInfeasibleCost;
  if (windows && !greenAtTime(windows, arrivalTime(g, it, tr.it_shift, tr.ft_shift))) return kInfeasibleCost;
  return tr.stage_cost + interpNext(j_next, rows, it0, tr.ft_shift);
}

// Longest run of moveCandidateRun.
constexpr int kMaxMoveRun = 4;

// moveCandidate at the n <= kMaxMoveRun consecutive time nodes it .. it + n - 1 into f[0 .. n-1], each to the
// bit: where the arrival has a fraction (ft_shift > 0) the bilinear value a node interpolates towards is the
// one its successor starts from, so n nodes read n + 1 of them instead of 2n (the GPU's relax kernel).
ECO_HD void moveCandidateRun(const float* j_next, const GridSpec& g, const Transition& tr, const CellRows& rows, int it,
                             int n, const float* windows, float* f) {
  const bool frac = tr.ft_shift > 0.0f;
  float j_carry = 0.0f;  // bilerp at the previous node's it0 + 1
  for (int q = 0; q < n; ++q) {
    const int it0 = it + q + tr.it_shift;
    if (it0 + (frac ? 1 : 0) > g.n_t - 1) {
      f[q] = kInfeasibleCost;
      continue;
    }
    const float j0 = (q > 0 && frac) ? j_carry : bilerp(j_next, rows, it0);
    const float j1 = frac ? bilerp(j_next, rows, it0 + 1) : j0;
    j_carry = j1;
    const bool red = windows && !greenAtTime(windows, arrivalTime(g, it + q, tr.it_shift, tr.ft_shift));
    f[q] = red ? kInfeasibleCost : tr.stage_cost + tlerp(j0, j1, tr.ft_shift);
  }
}

// Stopping at a signal (tr.stops at a kEndSignal position with green windows `windows`) from time node it
// with SoC soc_next on arrival and auxiliary current i_aux_a (auxCurrent at soc_next): F = (stage + waitCost)
// + J_{k+1}(v = 0, SoC after the wait, departure time); kInfeasibleCost when no green comes within the
// forecast or t_f, or the wait drains the SoC out of the window.
ECO_HD float signalStopCandidate(const float* j_next, const model::VehicleParams& vp, const GridSpec& g,
                                 const StepLimits& s, const float* windows, const Transition& tr, float soc_next,
                                 float i_aux_a, int it) {
  const float a_s = arrivalTime(g, it, tr.it_shift, tr.ft_shift);
  const float dep_s = departureTime(windows, a_s);
  if (dep_s < 0.0f) return kInfeasibleCost;
  const AxisPos pt = axisPos(dep_s, 0.0f, g.dt_grid_s, g.n_t, s.snap);
  if (!pt.inside) return kInfeasibleCost;
  const float wait_s = dep_s - a_s;
  const AxisPos ps = axisPos(model::socAfter(vp, soc_next, i_aux_a, wait_s), g.soc0, g.dsoc, g.n_soc, s.snap);
  if (!ps.inside) return kInfeasibleCost;
  const CellRows rows = cellRows(g, 0, 0.0f, ps.i, ps.f);
  return (tr.stage_cost + waitCost(vp, s.gamma, wait_s)) + interpNext(j_next, rows, pt.i, pt.f);
}

}  // namespace eco::dp
