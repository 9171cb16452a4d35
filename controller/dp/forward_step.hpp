#pragma once
// One step of the forward simulation of a solved policy from the measured (off-grid) state, as ECO_HD
// functions: the host's controlAt / simulateHorizon (policy_use.hpp) and the CUDA forward kernel (gpu/)
// run this very code, so a policy's status, first command and violation are the same on every backend.
//
//   forwardCandidate  F = c(x, u) + J_{k+1}(f(x, u)) of one control u at the continuous state x: the
//                     one-step look-ahead of policy_use.hpp. The caller tries the controls in ascending
//                     index and keeps a strictly lower F (ties: the lowest index), as the recursion does.
//   advanceCar        the model as plant under the chosen control: the state at position k+1, with the
//                     checks the recursion made on the grid redone at the continuous state (arrival
//                     within t_f, a crossing in green, the wait for the next green after a stop);
//                     advanceFrom the same from the model's step that forwardCandidate evaluated.
//   ForwardSummary    what a solve reports of the whole simulation (finishPolicy, solver_common.hpp).
#include <cstdint>
#include <type_traits>

#include "dp/horizon_problem.hpp"
#include "dp/policy.hpp"
#include "dp/transition.hpp"
#include "model/battery.hpp"
#include "model/spatial_step.hpp"

namespace eco::dp {

// The first constraint the forward simulation broke, at step k (from position k to k+1).
enum class ForwardViolation : std::uint8_t {
  kNone = 0,
  kNoFeasibleControl = 1,  // no control of the grid is a candidate at position k
  kModelRejects = 2,       // the model (torque, speed, battery current) rejects the command at position k
  kArrivalBeyondTf = 3,    // position k+1 reached after t_f
  kRedCrossing = 4,        // the signal at position k+1 crossed outside its green windows
  kNoGreenWithinTf = 5,    // stopped at the signal of position k+1 with no green before t_f
  kAuxLoadUnsupplied = 6,  // the battery cannot supply the auxiliary load while waiting at position k+1
};

// The measured state lies inside the grid's speed and SoC ranges; else the policy is not used at all.
ECO_HD bool initialInGrid(const GridSpec& g, const CarState& x) {
  return x.v_mps >= g.v0_mps && x.v_mps <= g.vMax() && x.soc >= g.soc0 && x.soc <= g.socMax();
}

// Arrival time t_rel_s + dt_s on the time axis, seen from node 0 (the shift a Transition has from a node);
// .inside is false beyond the grid.
ECO_HD AxisPos offGridArrival(const GridSpec& g, float t_rel_s, float dt_s, float snap) {
  return axisPos(t_rel_s + dt_s, 0.0f, g.dt_grid_s, g.n_t, snap);
}

// The model's step of a control at the continuous state and the battery current it draws: what advanceCar
// computes first, so that the forward simulation can drive on from the candidate it chose (advanceFrom)
// without evaluating the model twice.
struct ModelStep {
  model::StepResult r;
  float i_bat_a;
};

// F of control `control` (ie * n_tb + ib) at state x for step k with limits lim, green windows `windows`
// (null: no signal at position k+1) and J_{k+1} = j_next; kInfeasibleCost where it is not a candidate.
// *step gets its ModelStep (valid where F < kInfeasibleCost).
ECO_HD float forwardCandidate(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& lim,
                              const float* windows, const float* j_next, const CarState& x, int control,
                              ModelStep* step) {
  Transition tr = evalTransition(vp, g, lim, x.v_mps, g.tEng(control / g.n_tb), g.tBsg(control % g.n_tb), &step->r);
  if (!tr.feasible) return kInfeasibleCost;
  const AxisPos pt = offGridArrival(g, x.t_rel_s, tr.dt_s, lim.snap);
  if (!pt.inside) return kInfeasibleCost;
  tr.it_shift = pt.i;
  tr.ft_shift = pt.f;
  float soc_next = 0.0f;
  AxisPos ps;
  if (!socCurrent(vp, x.soc, tr.bat_power_w, &step->i_bat_a) ||
      !socFromCurrent(vp, g, x.soc, step->i_bat_a, tr.dt_s, lim.snap, &soc_next, &ps)) {
    return kInfeasibleCost;
  }
  if (windows && tr.stops) {
    float i_aux = 0.0f;
    if (!auxCurrent(vp, soc_next, &i_aux)) return kInfeasibleCost;
    return signalStopCandidate(j_next, vp, g, lim, windows, tr, soc_next, i_aux, 0);
  }
  return moveCandidate(j_next, g, tr, cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f), 0, windows);
}

ECO_HD float forwardCandidate(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& lim,
                              const float* windows, const float* j_next, const CarState& x, int control) {
  ModelStep step;
  return forwardCandidate(vp, g, lim, windows, j_next, x, control, &step);
}

// advanceCar's result.
struct CarStep {
  ForwardViolation violation;
  CarState next;     // at position k+1, after any wait at its signal (valid when violation == kNone)
  float fuel_g;      // cumulative from position 0, the engine restart after a wait included
  float wait_s;      // time stood at the signal of position k+1
  float accel_mps2;  // mean acceleration over the step
};

// The car still at x (cumulative fuel fuel_g), no violation yet.
ECO_HD CarStep carAt(const CarState& x, float fuel_g) {
  CarStep s;
  s.violation = ForwardViolation::kNone;
  s.next = x;
  s.fuel_g = fuel_g;
  s.wait_s = 0.0f;
  s.accel_mps2 = 0.0f;
  return s;
}

// Drives step k from x (cumulative fuel fuel_g) on the model's step m of its command, which the model
// accepted (r.feasible, the battery current within its limits).
ECO_HD CarStep advanceFrom(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& lim,
                           const float* windows, const CarState& x, float fuel_g, const ModelStep& m) {
  CarStep s = carAt(x, fuel_g);
  const model::StepResult& r = m.r;
  const float i_a = m.i_bat_a;
  // Arrival time as the DP judged it: the snapped shift of forwardCandidate, through arrivalTime.
  const AxisPos pt = offGridArrival(g, x.t_rel_s, r.dt_s, lim.snap);
  if (!pt.inside) {
    s.violation = ForwardViolation::kArrivalBeyondTf;
    return s;
  }
  s.next.v_mps = r.v_next_mps;
  s.next.soc = model::socAfter(vp, x.soc, i_a, r.dt_s);
  s.next.t_rel_s = arrivalTime(g, 0, pt.i, pt.f);
  s.fuel_g = fuel_g + r.fuel_g;
  s.accel_mps2 = r.accel_mps2;
  if (windows && r.v_next_mps > 0.0f && !greenAtTime(windows, s.next.t_rel_s)) {
    s.violation = ForwardViolation::kRedCrossing;
    return s;
  }
  if (windows && r.v_next_mps == 0.0f) {
    // The policy's time jump: wait for the next green.
    const float t_dep = departureTime(windows, s.next.t_rel_s);
    if (t_dep < 0.0f || t_dep > g.t(g.n_t - 1)) {
      s.violation = ForwardViolation::kNoGreenWithinTf;
      return s;
    }
    s.wait_s = t_dep - s.next.t_rel_s;
    float i_aux = 0.0f;
    if (!auxCurrent(vp, s.next.soc, &i_aux)) {
      s.violation = ForwardViolation::kAuxLoadUnsupplied;
      return s;
    }
    s.next.soc = model::socAfter(vp, s.next.soc, i_aux, s.wait_s);
    s.next.t_rel_s = t_dep;
    s.fuel_g += vp.eng_restart_fuel_g;
  }
  return s;
}

// Drives step k from x (cumulative fuel fuel_g) under (t_eng_nm, t_bsg_nm).
ECO_HD CarStep advanceCar(const model::VehicleParams& vp, const GridSpec& g, const StepLimits& lim,
                          const float* windows, const CarState& x, float fuel_g, float t_eng_nm, float t_bsg_nm) {
  ModelStep m;
  m.r = model::spatialStep(vp, x.v_mps, t_eng_nm, t_bsg_nm, lim.grade_rad, g.dd_m, lim.end_feature != kEndNone);
  m.i_bat_a = 0.0f;
  if (!m.r.feasible || !model::batteryCurrent_a(vp, x.soc, m.r.bat_power_w, &m.i_bat_a)) {
    CarStep s = carAt(x, fuel_g);
    s.violation = ForwardViolation::kModelRejects;
    return s;
  }
  return advanceFrom(vp, g, lim, windows, x, fuel_g, m);
}

// What a solve reports of the forward simulation from p.initial; plain bytes, so that the CUDA backend
// downloads it as it is and the host turns it into the Policy's fields (applyForwardSummary).
struct ForwardSummary {
  SolveStatus status;          // kInitialOutOfGrid, else kOk when violation == kNone, else kInfeasible
  ForwardViolation violation;  // the first one
  std::int16_t violation_step; // step k at which it happened (-1: none)
  std::int32_t first_control;  // the control chosen at the initial state (kNoControl: none)
  float first_cost;            // its F (kInfeasibleCost: none)
};
static_assert(std::is_trivially_copyable<ForwardSummary>::value, "ForwardSummary is downloaded as bytes");

}  // namespace eco::dp
