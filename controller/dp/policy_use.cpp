#include "dp/policy_use.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "dp/solver_common.hpp"

namespace eco::dp {

namespace {

// Shift of an off-grid arrival time t_rel_s + dt_s on the time axis, as a Transition's (it_shift, ft_shift)
// seen from node 0. False beyond the grid.
bool offGridShift(const GridSpec& g, float t_rel_s, float snap, Transition* tr) {
  const AxisPos pt = axisPos(t_rel_s + tr->dt_s, 0.0f, g.dt_grid_s, g.n_t, snap);
  if (!pt.inside) return false;
  tr->it_shift = pt.i;
  tr->ft_shift = pt.f;
  return true;
}

}  // namespace

Command controlAt(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp, int k,
                  const CarState& x) {
  if (k < 0 || k >= pol.n_steps || pol.n_steps != p.n_steps) {
    throw std::invalid_argument("controlAt: step " + std::to_string(k) + " outside a policy of " +
                                std::to_string(pol.n_steps) + " steps (problem has " + std::to_string(p.n_steps) + ")");
  }
  const GridSpec& g = p.grid;
  const StepLimits lim = stepLimits(p, k);
  const float* windows = p.signalWindows(k);
  const float* j_next = pol.costAt(k + 1);
  Command best;
  float best_f = kInfeasibleCost;
  for (int ie = 0; ie < g.n_te; ++ie) {
    for (int ib = 0; ib < g.n_tb; ++ib) {
      Transition tr = evalTransition(vp, g, lim, x.v_mps, g.tEng(ie), g.tBsg(ib));
      if (!tr.feasible || !offGridShift(g, x.t_rel_s, lim.snap, &tr)) continue;
      float soc_next = 0.0f;
      AxisPos ps;
      if (!socTransition(vp, g, x.soc, tr.bat_power_w, tr.dt_s, lim.snap, &soc_next, &ps)) continue;
      float f;
      if (windows && tr.stops) {
        float i_aux = 0.0f;
        if (!auxCurrent(vp, soc_next, &i_aux)) continue;
        f = signalStopCandidate(j_next, vp, g, lim, windows, tr, soc_next, i_aux, 0);
      } else {
        f = moveCandidate(j_next, g, tr, cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f), 0, windows);
      }
      if (f < best_f) {
        best_f = f;
        best.control = ie * g.n_tb + ib;
        best.t_eng_nm = g.tEng(ie);
        best.t_bsg_nm = g.tBsg(ib);
      }
    }
  }
  best.feasible = best.control >= 0;
  best.expected_cost = best_f;
  return best;
}

HorizonTrajectory simulateHorizon(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp,
                                  const CarState& x0) {
  const GridSpec& g = p.grid;
  HorizonTrajectory out;
  HorizonPoint pt;
  pt.v_mps = x0.v_mps;
  pt.soc = x0.soc;
  pt.t_rel_s = x0.t_rel_s;
  out.points.push_back(pt);
  for (int k = 0; k < p.n_steps; ++k) {
    HorizonPoint& cur = out.points.back();
    const CarState x{cur.v_mps, cur.soc, cur.t_rel_s};
    cur.cmd = controlAt(p, pol, vp, k, x);
    if (!cur.cmd.feasible) {
      out.violation = "no feasible control at position " + std::to_string(k);
      return out;
    }
    const std::uint8_t feature = p.end_feature[k];
    const model::StepResult r = model::spatialStep(vp, x.v_mps, cur.cmd.t_eng_nm, cur.cmd.t_bsg_nm, p.grade_rad[k],
                                                   g.dd_m, feature != kEndNone);
    float i_a = 0.0f;
    if (!r.feasible || !model::batteryCurrent_a(vp, x.soc, r.bat_power_w, &i_a)) {
      out.violation = "model rejects the command at position " + std::to_string(k);
      return out;
    }
    // Arrival time as the DP judged it (the snapped shift of controlAt, arrivalTime).
    Transition shift;
    shift.dt_s = r.dt_s;
    if (!offGridShift(g, x.t_rel_s, p.snap_fraction, &shift)) {
      out.violation = "arrival beyond t_f at position " + std::to_string(k + 1);
      return out;
    }
    HorizonPoint nx;
    nx.k = k + 1;
    nx.v_mps = r.v_next_mps;
    nx.soc = model::socAfter(vp, x.soc, i_a, r.dt_s);
    nx.t_rel_s = arrivalTime(g, 0, shift.it_shift, shift.ft_shift);
    nx.fuel_g = cur.fuel_g + r.fuel_g;
    nx.accel_mps2 = r.accel_mps2;
    const float* windows = p.signalWindows(k);
    if (windows && r.v_next_mps > 0.0f && !greenAtTime(windows, nx.t_rel_s)) {
      out.violation = "crossing in red at position " + std::to_string(k + 1);
      return out;
    }
    if (windows && r.v_next_mps == 0.0f) {
      // The policy's time jump: wait for the next green.
      const float t_dep = departureTime(windows, nx.t_rel_s);
      if (t_dep < 0.0f || t_dep > g.t(g.n_t - 1)) {
        out.violation = "no green within t_f at position " + std::to_string(k + 1);
        return out;
      }
      nx.wait_s = t_dep - nx.t_rel_s;
      float i_aux = 0.0f;
      if (!auxCurrent(vp, nx.soc, &i_aux)) {
        out.violation = "battery cannot supply the auxiliary load at position " + std::to_string(k + 1);
        return out;
      }
      nx.soc = model::socAfter(vp, nx.soc, i_aux, nx.wait_s);
      nx.t_rel_s = t_dep;
      nx.fuel_g += vp.eng_restart_fuel_g;
    }
    out.points.push_back(nx);
  }
  out.feasible = true;
  return out;
}

}  // namespace eco::dp
