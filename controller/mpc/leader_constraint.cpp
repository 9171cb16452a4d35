#include "mpc/leader_constraint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// The earliest the car's front can pass x_m ahead of position 0 (from the measured speed at a_max up to the
// horizon's fastest limit): a leader window opening no later than this constrains nothing, and a position
// turned into a line changes the DP's value there (a plan 0.8 m/s slower behind a leader 60 m ahead at the
// same speed), so such positions are left as they are.
class EarliestPossible {
 public:
  explicit EarliestPossible(const dp::HorizonProblem& p)
      : v_top_(std::max<double>(*std::max_element(p.v_max_mps.begin(), p.v_max_mps.end()), 0.1)),
        v_0_(std::min<double>(std::max(p.initial.v_mps, 0.0f), v_top_)),
        a_(std::max<double>(p.accel_max_mps2, 0.1)),
        x_acc_((v_top_ * v_top_ - v_0_ * v_0_) / (2.0 * a_)) {}
  double at_s(double x_m) const {
    if (x_m <= x_acc_) return (std::sqrt(v_0_ * v_0_ + 2.0 * a_ * x_m) - v_0_) / a_;
    return (v_top_ - v_0_) / a_ + (x_m - x_acc_) / v_top_;
  }

 private:
  double v_top_, v_0_, a_, x_acc_;
};

}  // namespace

double FollowRule::headway_s(double h_0_s, double t_l_s) const {
  const double t_0 = std::clamp(h_0_s, min_headway_s, time_headway_s);
  return t_0 + (time_headway_s - t_0) * std::clamp(t_l_s / headway_recovery_s, 0.0, 1.0);
}

double FollowRule::measuredHeadway_s(double gap_m, double speed_mps) const {
  if (!(speed_mps > kBackwardSpeed_mps)) return std::numeric_limits<double>::infinity();
  return (gap_m - standstill_gap_m) / speed_mps;
}

double earliestArrival_s(const LeaderPrediction& leader, const FollowRule& rule, double x_m) {
  const double t_l = leader.timeAt(x_m + rule.standstill_gap_m);
  return t_l + rule.headway_s(rule.measuredHeadway_s(leader.gap_m(), leader.speed_mps(0.0)), t_l);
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
  const EarliestPossible earliest(*p);
  for (int k = 0; k < p->n_steps; ++k) {
    const double x_m = (k + 1) * dd - ahead_m;
    const double t_min = earliestDeparture_s(leader, rule, x_m, dd, p->grid.vMax()) - slack_s;
    if (t_min <= earliest.at_s(x_m)) continue;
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

bool addPaceCost(const LeaderPrediction& leader, const FollowRule& rule, const PaceCost& pace, double ahead_m,
                 dp::HorizonProblem* p) {
  const double h_0 = rule.measuredHeadway_s(leader.gap_m(), leader.speed_mps(0.0));
  if (!(pace.cost_per_s > 0.0) || !std::isfinite(h_0)) return false;
  const double x_end = p->n_steps * p->grid.dd_m - ahead_m;
  const double t_leader = leader.timeAt(x_end + rule.standstill_gap_m);
  if (!(t_leader < kLeaderNever_s)) return false;
  const double t_keep = t_leader + std::max(h_0, rule.time_headway_s) + pace.tolerance_s;
  const dp::GridSpec& g = p->grid;
  for (int it = 0; it < g.n_t; ++it) {
    const double late_s = g.t(it) - t_keep;
    if (late_s <= 0.0) continue;
    const float cost = static_cast<float>(pace.cost_per_s * late_s);
    for (int iv = 0; iv < g.n_v; ++iv) {
      for (int isoc = 0; isoc < g.n_soc; ++isoc) {
        float& c = p->terminal_cost[g.stateIndex(iv, isoc, it)];
        if (c < dp::kFeasibleLimit) c += cost;
      }
    }
  }
  return true;
}

}  // namespace eco::mpc
