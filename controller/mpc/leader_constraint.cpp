#include "mpc/leader_constraint.hpp"

#include <algorithm>

#include "dp/transition.hpp"

namespace eco::mpc {

namespace {

constexpr float kOpenEnd_s = 1.0e6f;  // "from here on": beyond any time axis (problem_builder's open end)

// Cuts the windows w of one signal position to [t_min, inf): a window ending before t_min goes, one
// straddling it starts there; the kept windows stay sorted, the freed pairs unused (start = end = 0).
void cutWindows(float t_min_s, float* w) {
  float kept[dp::kGreenWindowFloats] = {};
  int n = 0;
  for (int i = 0; i < dp::kMaxGreenWindows; ++i) {
    const float start = std::max(w[2 * i], t_min_s), end = w[2 * i + 1];
    if (w[2 * i] < w[2 * i + 1] && start < end) {
      kept[2 * n] = start;
      kept[2 * n + 1] = end;
      ++n;
    }
  }
  std::copy(kept, kept + dp::kGreenWindowFloats, w);
}

}  // namespace

double earliestArrival_s(const LeaderPrediction& leader, const FollowRule& rule, double x_m) {
  return leader.timeAt(x_m + rule.standstill_gap_m) + rule.time_headway_s;
}

double earliestDeparture_s(const LeaderPrediction& leader, const FollowRule& rule, double x_m, double dd_m,
                           double v_top_mps) {
  const double move_s = earliestArrival_s(leader, rule, x_m);
  const double stand_next_s = leader.timeAt(x_m + dd_m + rule.standstill_gap_m) - dd_m / v_top_mps;
  return std::max(move_s, stand_next_s);
}

int applyLeaderConstraint(const LeaderPrediction& leader, const FollowRule& rule, const route::Route& route,
                          double ahead_m, dp::HorizonProblem* p) {
  int constrained = 0;
  const double dd = p->grid.dd_m;
  // The DP rounds the boundary of the feasible set to the nearest time node each step (transition.hpp): a
  // window that opens a fraction of a node after the car could arrive would read as closed from the node
  // before. Half a node of slack keeps such plans feasible; the command's cap (capForFollowRule) holds the
  // full headway.
  const double slack_s = 0.5 * p->grid.dt_grid_s;
  for (int k = 0; k < p->n_steps; ++k) {
    const double t_min =
        earliestDeparture_s(leader, rule, (k + 1) * dd - ahead_m, dd, p->grid.vMax()) - slack_s;
    if (t_min <= 0.0) continue;
    const float t_min_f = static_cast<float>(std::min(t_min, static_cast<double>(kOpenEnd_s)));
    float* w = p->green_windows.data() + static_cast<size_t>(k) * dp::kGreenWindowFloats;
    if (p->end_feature[k] == dp::kEndSignal) {
      cutWindows(t_min_f, w);
    } else if (p->end_feature[k] == dp::kEndNone) {
      p->end_feature[k] = dp::kEndSignal;
      std::fill(w, w + dp::kGreenWindowFloats, 0.0f);
      if (t_min_f < kOpenEnd_s) {
        w[0] = t_min_f;
        w[1] = kOpenEnd_s;
      }
      p->v_min_mps[k + 1] = route.v_min_mps[p->start_station + k + 1];
    } else {
      continue;
    }
    ++constrained;
  }
  return constrained;
}

}  // namespace eco::mpc
