// The leader's predicted motion (mpc/leader_prediction.hpp) and its constraint on the horizon problem
// (mpc/leader_constraint.hpp): a stopped leader makes the plan stop behind it, a leader at constant speed is
// never closed in under the following gap, and the DP-MPC relaxes the constraint rather than fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "dp/dp_solver.hpp"
#include "dp/policy_use.hpp"
#include "dp/problem_builder.hpp"
#include "dp_test_fixtures.hpp"
#include "mpc/dp_mpc.hpp"
#include "mpc/leader_constraint.hpp"
#include "mpc/leader_prediction.hpp"

namespace eco::mpc {
namespace {

using dp::BenchScenario;
using dp::GridSpec;
using dp::HorizonProblem;

// Station 30 of the bench corridor (300 m): no signal and no stop sign in the next 200 m.
constexpr int kFreeStation = 30;

// The paper grid (1 s on the time axis: the coarse grid's 4 s cannot hold a 1.5 s headway).
GridSpec paperGrid() { return dp::makeGrid(dp::GridOptions{}, dp::vehicle()); }

dp::DpSettings settingsWithGamma(float gamma) {
  dp::DpSettings st;
  st.gamma = gamma;
  return st;
}

struct Fixture {
  explicit Fixture(GridSpec grid = paperGrid(), float gamma = static_cast<float>(dp::kDefaultGamma))
      : g(grid), st(settingsWithGamma(gamma)) {}
  GridSpec g;
  dp::DpSettings st;
  BenchScenario sc = dp::makeBenchScenario(g, dp::vehicle());
  dp::RouteValue rv = dp::benchRouteValue(sc, g, st);

  HorizonProblem problem(int station, double t_s, float v_mps) const {
    HorizonProblem p;
    const dp::CarState x{v_mps, sc.soc_start, 0.0f};
    dp::buildHorizonProblem(sc.route, station, t_s,
                            dp::forecastFixedTime(sc.route, sc.signals, station, t_s, v_mps, g.tf_s(), st), rv, g, st,
                            x, &p);
    return p;
  }
};

TEST(LeaderPrediction, ConstantSpeedAndItsInverse) {
  const LeaderPrediction p(LeaderState{20.0, 8.0, 0.0, 14.0}, 80.0);
  EXPECT_NEAR(p.position_m(10.0), 100.0, 1e-9);
  EXPECT_NEAR(p.timeAt(100.0), 10.0, 1e-9);
  EXPECT_NEAR(p.timeAt(4.0), -2.0, 1e-9) << "behind the leader's rear now: the measured speed backwards";
  EXPECT_EQ(p.timeAt(20.0 + 8.0 * 81.0), kLeaderNever_s) << "beyond the span";
}

TEST(LeaderPrediction, AccelerationDecaysAndNeverGoesBackwards) {
  const LeaderModel m;
  // Accelerating at 1 m/s^2 from 5 m/s: it settles at 5 + 1 x tau.
  const LeaderPrediction up(LeaderState{10.0, 5.0, 1.0, 14.0}, 60.0, m);
  EXPECT_NEAR(up.speed_mps(40.0), 5.0 + m.accel_decay_s, 0.05);
  // Braking hard at 10 m/s (10 / tau > 4 m/s^2): it stops, and stays (no release), never backwards.
  const LeaderPrediction down(LeaderState{30.0, 10.0, -6.0, 14.0}, 60.0, m);
  double last = down.position_m(0.0);
  for (double t = 0.1; t <= 60.0; t += 0.1) {
    EXPECT_GE(down.position_m(t), last - 1e-9) << "t = " << t;
    last = down.position_m(t);
  }
  EXPECT_EQ(down.speed_mps(30.0), 0.0);
  EXPECT_EQ(down.timeAt(down.position_m(60.0) + 0.5), kLeaderNever_s);
  // Capped at the road's limit.
  const LeaderPrediction capped(LeaderState{10.0, 13.0, 2.0, 13.9}, 30.0, m);
  EXPECT_LE(capped.speed_mps(20.0), 13.9);
  EXPECT_THROW(LeaderPrediction(LeaderState{10.0, 5.0, 0.0, 0.0}, 30.0), std::invalid_argument);
}

TEST(LeaderPrediction, StandingLeaderStartsAtItsRelease) {
  const LeaderModel m;
  const LeaderPrediction p(LeaderState{50.0, 0.0, 0.0, 14.0, 20.0}, 80.0, m);
  EXPECT_NEAR(p.position_m(19.9), 50.0, 1e-9);
  EXPECT_NEAR(p.position_m(30.0), 50.0 + 0.5 * m.restart_accel_mps2 * 100.0, 0.5);
}

// The plan's arrival at each position (forward simulation of the solved policy).
// A plan whose forward simulation breaks a constraint late in the horizon (the DP's node rounding) still
// gives its first command and the points before (the MPC's plan_incomplete).
dp::HorizonTrajectory plan(const Fixture& f, const HorizonProblem& p) {
  auto solver = dp::makeSolver(dp::Backend::kCpuParallel, f.g, dp::vehicle());
  const dp::Policy pol = solver->solve(p);
  EXPECT_TRUE(pol.first_command.feasible) << pol.violation;
  return dp::simulateHorizon(p, pol, dp::vehicle(), p.initial);
}

TEST(LeaderConstraint, PlanStopsBehindAStoppedLeader) {
  const Fixture f;
  HorizonProblem p = f.problem(kFreeStation, 0.0, 10.0f);
  const FollowRule rule;
  const double release_s = 30.0;
  const LeaderPrediction leader(LeaderState{50.0, 0.0, 0.0, 13.9, release_s}, f.g.tf_s());
  EXPECT_GT(applyLeaderConstraint(leader, rule, f.sc.route, 0.0, &p), 0);
  const dp::HorizonTrajectory tr = plan(f, p);
  ASSERT_TRUE(tr.feasible) << tr.violation;
  bool stopped_behind = false;
  for (const dp::HorizonPoint& pt : tr.points) {
    const double x = pt.k * f.g.dd_m;
    const double arrival = pt.t_rel_s - pt.wait_s;
    if (x + rule.standstill_gap_m > 50.0) {
      EXPECT_GE(arrival, release_s - 0.5 * f.g.dt_grid_s) << "position " << pt.k << " reached before the leader left";
    } else if (pt.v_mps == 0.0f && pt.wait_s > 0.0f) {
      stopped_behind = true;
    }
    EXPECT_GE(arrival, leader.timeAt(x + rule.standstill_gap_m) - 0.5 * f.g.dt_grid_s - 1e-3)
        << "standing inside the gap at " << pt.k;
  }
  EXPECT_TRUE(stopped_behind) << "the plan waits behind the leader, at a station short of it";
}

TEST(LeaderConstraint, PlanNeverClosesUnderTheGapOfAConstantSpeedLeader) {
  const Fixture f;
  const FollowRule rule;
  for (const double v_lead : {6.0, 9.0, 12.0}) {
    // The car a little faster than the leader, 25 m behind it: it must slow down to keep the gap.
    HorizonProblem p = f.problem(kFreeStation, 0.0, static_cast<float>(v_lead + 2.0));
    const LeaderPrediction leader(LeaderState{25.0, v_lead, 0.0, 13.9}, f.g.tf_s());
    applyLeaderConstraint(leader, rule, f.sc.route, 0.0, &p);
    const dp::HorizonTrajectory tr = plan(f, p);
    ASSERT_GE(tr.points.size(), static_cast<size_t>(p.n_steps / 2)) << "v_lead " << v_lead << ": " << tr.violation;
    for (const dp::HorizonPoint& pt : tr.points) {
      if (pt.k == 0) continue;
      const double x = pt.k * f.g.dd_m;
      const double arrival = pt.t_rel_s - pt.wait_s;
      // The leader's rear at arrival is at least s_0 plus its T_h of driving ahead of the car's front.
      // (less the half time node of slack the constraint grants the DP's rounding, leader_constraint.cpp)
      const double slack_m = v_lead * 0.5 * f.g.dt_grid_s;
      EXPECT_GE(leader.position_m(arrival) - x, rule.standstill_gap_m + v_lead * rule.time_headway_s - slack_m - 1e-3)
          << "v_lead " << v_lead << ", position " << pt.k << " at " << arrival << " s";
    }
  }
}

TEST(FollowRule, HeadwayRecoversFromACutInWithoutGoingBelowIt) {
  const FollowRule rule;
  EXPECT_DOUBLE_EQ(rule.headway_s(0.8, -1.0), 0.8) << "not closed in below the measured headway";
  EXPECT_DOUBLE_EQ(rule.headway_s(0.8, 0.5 * rule.headway_recovery_s), 0.9);
  EXPECT_DOUBLE_EQ(rule.headway_s(0.8, 2.0 * rule.headway_recovery_s), rule.time_headway_s);
  EXPECT_DOUBLE_EQ(rule.headway_s(0.1, 0.0), rule.min_headway_s) << "never below the minimum";
  EXPECT_DOUBLE_EQ(rule.headway_s(3.0, 0.0), rule.time_headway_s) << "a longer gap keeps the rule's";
  EXPECT_TRUE(std::isinf(rule.measuredHeadway_s(20.0, 0.0))) << "a standing leader: the standstill gap alone";
  EXPECT_DOUBLE_EQ(rule.measuredHeadway_s(19.0, 16.0), 1.0);
}

TEST(LeaderConstraint, AFasterCarCuttingInChangesNothingItNeedNot) {
  const Fixture f;
  const FollowRule rule;
  const float v_car = 12.0f;
  // 13.5 m/s, 12 m ahead: 0.67 s of headway, 1.5 m/s faster than the car, so the gap opens by itself (the full
  // headway at once would need 9.3 m/s over the first 10 m).
  const LeaderPrediction leader(LeaderState{12.0, 13.5, 0.0, 13.9}, f.g.tf_s());
  const dp::HorizonTrajectory free = plan(f, f.problem(kFreeStation, 0.0, v_car));
  HorizonProblem p = f.problem(kFreeStation, 0.0, v_car);
  applyLeaderConstraint(leader, rule, f.sc.route, 0.0, &p);
  const dp::HorizonTrajectory tr = plan(f, p);
  ASSERT_GE(tr.points.size(), static_cast<size_t>(p.n_steps / 2)) << tr.violation;
  const double h_0 = rule.measuredHeadway_s(12.0, 13.5);
  for (size_t i = 1; i < std::min(tr.points.size(), free.points.size()); ++i) {
    const dp::HorizonPoint& pt = tr.points[i];
    EXPECT_NEAR(pt.v_mps, free.points[i].v_mps, 0.5f) << "position " << pt.k << ": the free road's plan";
    const double x = pt.k * f.g.dd_m;
    const double arrival = pt.t_rel_s - pt.wait_s;
    const double t_l = leader.timeAt(x + rule.standstill_gap_m);
    EXPECT_GE(arrival, t_l + rule.headway_s(h_0, t_l) - 0.5 * f.g.dt_grid_s - 1e-3)
        << "closer than the recovering headway at position " << pt.k;
  }
}

// The time the plan's front reaches the horizon's end (its last point, which is the end when the plan is complete).
double endArrival_s(const dp::HorizonTrajectory& tr) { return tr.points.back().t_rel_s - tr.points.back().wait_s; }

TEST(PaceCost, TheCarKeepsItsGapToALeaderAtTheLimit) {
  const Fixture f(paperGrid(), 0.95f);  // time cheap: the open road's pace is well below the limit
  const FollowRule rule;
  const float v_car = 11.0f;
  // 40 m ahead at the road's limit: 2.7 s of headway that the open road's value lets grow.
  const LeaderPrediction leader(LeaderState{40.0, 13.9, 0.0, 13.9}, f.g.tf_s());
  HorizonProblem own = f.problem(kFreeStation, 0.0, v_car);
  applyLeaderConstraint(leader, rule, f.sc.route, 0.0, &own);
  HorizonProblem paced = own;
  ASSERT_TRUE(addPaceCost(leader, rule, PaceCost{}, 0.0, &paced));
  const dp::HorizonTrajectory a = plan(f, own), b = plan(f, paced);
  ASSERT_TRUE(a.feasible) << a.violation;
  ASSERT_TRUE(b.feasible) << b.violation;
  const double x_end = own.n_steps * f.g.dd_m;
  const double t_keep = leader.timeAt(x_end + rule.standstill_gap_m) + rule.measuredHeadway_s(40.0, 13.9) +
                        PaceCost{}.tolerance_s;
  EXPECT_GT(endArrival_s(a), t_keep + 0.5) << "the open road's pace falls behind the leader";
  EXPECT_LE(endArrival_s(b), t_keep + 0.5 * f.g.dt_grid_s) << "the paced plan keeps the gap";
}

TEST(PaceCost, NothingForAStandingLeaderOrWhenOff) {
  const Fixture f;
  const FollowRule rule;
  HorizonProblem p = f.problem(kFreeStation, 0.0, 10.0f);
  const std::vector<float> terminal = p.terminal_cost;
  const LeaderPrediction standing(LeaderState{50.0, 0.0, 0.0, 13.9, 30.0}, f.g.tf_s());
  EXPECT_FALSE(addPaceCost(standing, rule, PaceCost{}, 0.0, &p)) << "a queue's pace is its release";
  const LeaderPrediction moving(LeaderState{40.0, 13.9, 0.0, 13.9}, f.g.tf_s());
  PaceCost off;
  off.cost_per_s = 0.0;
  EXPECT_FALSE(addPaceCost(moving, rule, off, 0.0, &p));
  EXPECT_EQ(p.terminal_cost, terminal);
}

TEST(LeaderConstraint, SignalWindowsAreCutAtTheEarliestDeparture) {
  const Fixture f(dp::coarseGrid());
  HorizonProblem p = f.problem(20, 0.0, 10.0f);  // the signal at 250 m: position 5
  const int k = 4;
  ASSERT_EQ(p.end_feature[k], dp::kEndSignal);
  const LeaderPrediction leader(LeaderState{10.0, 4.0, 0.0, 13.9}, f.g.tf_s());
  const FollowRule rule;
  applyLeaderConstraint(leader, rule, f.sc.route, 0.0, &p);
  p.validate();
  const float t_min =
      static_cast<float>(earliestDeparture_s(leader, rule, 50.0, f.g.dd_m, f.g.vMax()) - 0.5 * f.g.dt_grid_s);
  EXPECT_GT(t_min, 0.0f);
  const float* w = p.windows(k);
  for (int i = 0; i < dp::kMaxGreenWindows; ++i) {
    if (w[2 * i] < w[2 * i + 1]) {
      EXPECT_GE(w[2 * i], t_min) << "window " << i;
    }
  }
  EXPECT_FALSE(dp::greenAtTime(w, t_min - 0.5f));
}

TEST(LeaderConstraint, SerialAndParallelAgreeOnAConstrainedHorizon) {
  const Fixture f(dp::coarseGrid());
  HorizonProblem p = f.problem(kFreeStation, 0.0, 10.0f);
  applyLeaderConstraint(LeaderPrediction(LeaderState{35.0, 0.0, 0.0, 13.9, 15.0}, f.g.tf_s()), FollowRule{},
                        f.sc.route, 0.0, &p);
  const dp::Policy a = dp::makeSolver(dp::Backend::kCpuSerial, f.g, dp::vehicle())->solve(p);
  const dp::Policy b = dp::makeSolver(dp::Backend::kCpuParallel, f.g, dp::vehicle())->solve(p);
  for (int k = 0; k <= p.n_steps; ++k) {
    EXPECT_EQ(std::memcmp(a.costAt(k), b.costAt(k), sizeof(float) * f.g.nStates()), 0) << "position " << k;
  }
}

TEST(LeaderConstraint, MpcRelaxesAnUnreachableGap) {
  const Fixture f;
  DpMpc ctl(f.sc.route, f.g, dp::vehicle(), f.st, f.rv, dp::Backend::kCpuParallel);
  MpcInput in;
  in.station = kFreeStation;
  in.v_mps = 12.0f;
  in.soc = f.sc.soc_start;
  in.spat = dp::forecastFixedTime(f.sc.route, f.sc.signals, in.station, in.t_s, in.v_mps, f.g.tf_s(), f.st);
  in.leader.present = true;
  in.leader.gap_m = 60.0;  // standing 60 m ahead, released at 20 s: the car can stop behind it
  in.leader.release_s = 20.0;
  const MpcOutput ok = ctl.step(in);
  EXPECT_TRUE(ok.cmd.feasible);
  EXPECT_GT(ok.leader_positions, 0);
  EXPECT_FALSE(ok.leader_relaxed);
  EXPECT_LT(ok.v_target_mps, in.v_mps) << "it slows for the leader";
  in.leader.gap_m = 3.0;  // 3 m ahead at 12 m/s: no plan keeps the gap
  const MpcOutput relaxed = ctl.step(in);
  EXPECT_TRUE(relaxed.leader_relaxed);
  EXPECT_TRUE(relaxed.cmd.feasible) << "solved again without the leader";
  EXPECT_EQ(relaxed.leader_positions, 0);
}

}  // namespace
}  // namespace eco::mpc
