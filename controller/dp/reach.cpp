#include "dp/reach.hpp"

#include <algorithm>
#include <cmath>

#include "model/battery.hpp"

namespace eco::dp {

namespace {

// Relative slack on every bound: the model's float arithmetic may land a hair beyond the exact kinematics.
constexpr float kSlack = 1.0e-3f;

int clampNode(float x, int n) { return std::min(std::max(static_cast<int>(std::floor(x)), 0), n - 1); }

}  // namespace

void reachBoxes(const HorizonProblem& p, const model::VehicleParams& vp, bool reachable_only,
                std::vector<ReachBox>* out) {
  const GridSpec& g = p.grid;
  out->resize(p.n_steps);
  if (!reachable_only) {
    std::fill(out->begin(), out->end(), ReachBox{0, g.n_v - 1, 0, g.n_soc - 1, 0, g.n_t - 1});
    return;
  }
  // Position 0: the nodes around the measured state (t = 0).
  const float v0 = (p.initial.v_mps - g.v0_mps) / g.dv_mps;
  const float soc0 = (p.initial.soc - g.soc0) / g.dsoc;
  ReachBox b{clampNode(v0, g.n_v),     clampNode(v0 + 1.0f, g.n_v), clampNode(soc0, g.n_soc),
             clampNode(soc0 + 1.0f, g.n_soc), 0, std::min(1, g.n_t - 1)};
  (*out)[0] = b;
  for (int k = 0; k + 1 < p.n_steps; ++k) {
    if (b.iv_lo > b.iv_hi || b.is_lo > b.is_hi || b.it_lo > b.it_hi) {  // nothing reachable, nor further on
      (*out)[k + 1] = b;
      continue;
    }
    const float v_lo = g.v(b.iv_lo), v_hi = g.v(b.iv_hi);
    // Speeds at position k + 1 (evalTransition: a in [a_min, a_max], v <= v_max, v >= v_min unless it stops
    // at a stop line, where a deceleration that would stop short ends at v = 0).
    const float dd = g.dd_m;
    float v1_hi = std::sqrt(v_hi * v_hi + 2.0f * p.accel_max_mps2 * dd);
    v1_hi = std::min(v1_hi, p.v_max_mps[k + 1]) * (1.0f + kSlack);
    float v1_lo = 0.0f;
    if (p.end_feature[k] == kEndNone) {
      const float braked = std::sqrt(std::max(0.0f, v_lo * v_lo + 2.0f * p.accel_min_mps2 * dd));
      v1_lo = std::max(braked, p.v_min_mps[k + 1]) * (1.0f - kSlack);
    }
    ReachBox nb;
    // Interpolation reads the node below a speed and the one above it.
    nb.iv_lo = clampNode((v1_lo - g.v0_mps) / g.dv_mps, g.n_v);
    nb.iv_hi = std::min(static_cast<int>(std::floor((v1_hi - g.v0_mps) / g.dv_mps)) + 1, g.n_v - 1);
    if (v1_lo > v1_hi) nb.iv_lo = nb.iv_hi + 1;
    // Times: dt = dd / mean speed of the step. From node it the DP reads it + floor(dt / dt_grid) and the
    // node after it.
    const float dt_min = dd / (0.5f * (v_hi + v1_hi)) * (1.0f - kSlack);
    nb.it_lo = std::min(b.it_lo + static_cast<int>(std::floor(dt_min / g.dt_grid_s)), g.n_t - 1);
    const float v_sum_lo = v_lo + v1_lo;
    // The longest the step lasts: dd over the lowest mean speed, and at a signal's line the wait too, up to
    // the latest departure (bounded by the latest node here, less the earliest before).
    float step_s = g.tf_s();
    if (v_sum_lo < 1.0e-3f) {
      nb.it_hi = g.n_t - 1;  // a step from (near) rest to (near) rest: no bound on its time
    } else {
      const float dt_max = 2.0f * dd / v_sum_lo * (1.0f + kSlack);
      float t_hi = g.t(b.it_hi) + dt_max;
      step_s = dt_max;
      // Standing at a signal's line: it leaves at the start of the next green (departureTime grows with
      // the arrival time, so the latest arrival gives the latest departure).
      if (p.end_feature[k] == kEndSignal) {
        t_hi = std::max(t_hi, departureTime(p.windows(k), t_hi));
        step_s = t_hi - g.t(b.it_lo);
      }
      nb.it_hi = std::min(static_cast<int>(std::floor(t_hi / g.dt_grid_s)) + 1, g.n_t - 1);
    }
    // SoC: at no more than the pack's current limits either way over the step (the auxiliary load's current
    // while standing is within them).
    const float soc_lo = model::socAfter(vp, g.soc(b.is_lo), vp.bat_max_discharge_a, step_s);
    const float soc_hi = model::socAfter(vp, g.soc(b.is_hi), -vp.bat_max_charge_a, step_s);
    nb.is_lo = clampNode((soc_lo - g.soc0) / g.dsoc, g.n_soc);
    nb.is_hi = std::min(static_cast<int>(std::floor((soc_hi - g.soc0) / g.dsoc)) + 1, g.n_soc - 1);
    (*out)[k + 1] = nb;
    b = nb;
  }
}

}  // namespace eco::dp
