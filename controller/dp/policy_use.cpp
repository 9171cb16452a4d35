#include "dp/policy_use.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "dp/solver_common.hpp"

namespace eco::dp {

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
  for (int c = 0; c < g.nControls(); ++c) {
    const float f = forwardCandidate(vp, g, lim, windows, j_next, x, c);
    if (f < best_f) {
      best_f = f;
      best.control = c;
    }
  }
  best.feasible = best.control >= 0;
  if (best.feasible) {
    best.t_eng_nm = g.tEng(best.control / g.n_tb);
    best.t_bsg_nm = g.tBsg(best.control % g.n_tb);
  }
  best.expected_cost = best_f;
  return best;
}

std::string violationText(ForwardViolation v, int k) {
  const std::string here = std::to_string(k), next = std::to_string(k + 1);
  switch (v) {
    case ForwardViolation::kNone:
      return "";
    case ForwardViolation::kNoFeasibleControl:
      return "no feasible control at position " + here;
    case ForwardViolation::kModelRejects:
      return "model rejects the command at position " + here;
    case ForwardViolation::kArrivalBeyondTf:
      return "arrival beyond t_f at position " + next;
    case ForwardViolation::kRedCrossing:
      return "crossing in red at position " + next;
    case ForwardViolation::kNoGreenWithinTf:
      return "no green within t_f at position " + next;
    case ForwardViolation::kAuxLoadUnsupplied:
      return "battery cannot supply the auxiliary load at position " + next;
  }
  return "unknown violation " + std::to_string(static_cast<int>(v)) + " at step " + here;
}

HorizonTrajectory simulateHorizon(const HorizonProblem& p, const Policy& pol, const model::VehicleParams& vp,
                                  const CarState& x0) {
  HorizonTrajectory out;
  HorizonPoint pt;
  pt.v_mps = x0.v_mps;
  pt.soc = x0.soc;
  pt.t_rel_s = x0.t_rel_s;
  out.points.push_back(pt);
  const auto fail = [&out](ForwardViolation v, int k) {
    out.cause = v;
    out.cause_step = k;
    out.violation = violationText(v, k);
  };
  for (int k = 0; k < p.n_steps; ++k) {
    HorizonPoint& cur = out.points.back();
    const CarState x{cur.v_mps, cur.soc, cur.t_rel_s};
    cur.cmd = controlAt(p, pol, vp, k, x);
    if (!cur.cmd.feasible) {
      fail(ForwardViolation::kNoFeasibleControl, k);
      return out;
    }
    const CarStep s =
        advanceCar(vp, p.grid, stepLimits(p, k), p.signalWindows(k), x, cur.fuel_g, cur.cmd.t_eng_nm, cur.cmd.t_bsg_nm);
    if (s.violation != ForwardViolation::kNone) {
      fail(s.violation, k);
      return out;
    }
    HorizonPoint nx;
    nx.k = k + 1;
    nx.v_mps = s.next.v_mps;
    nx.soc = s.next.soc;
    nx.t_rel_s = s.next.t_rel_s;
    nx.wait_s = s.wait_s;
    nx.fuel_g = s.fuel_g;
    nx.accel_mps2 = s.accel_mps2;
    out.points.push_back(nx);
  }
  out.feasible = true;
  return out;
}

}  // namespace eco::dp
