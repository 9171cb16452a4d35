// eco-approach (cosim/runner/eco_approach.hpp): the trajectory time and the advisory's choice of green.
#include <gtest/gtest.h>

#include <cmath>

#include "cosim/runner/eco_approach.hpp"
#include "signal_fixtures.hpp"

namespace eco::cosim {
namespace {

using fixture::oneSignalRoad;

TEST(EcoApproachTime, CruiseAndSpeedChangeAddUp) {
  // 10 -> 15 m/s at 1 m/s^2: 5 s over 62.5 m, then 137.5 m at 15 m/s.
  EXPECT_NEAR(ecoApproachTime_s(200.0, 10.0, 15.0, 1.0, 2.0), 5.0 + 137.5 / 15.0, 1e-9);
  // 10 -> 5 m/s at 2 m/s^2: 2.5 s over 18.75 m, then 181.25 m at 5 m/s.
  EXPECT_NEAR(ecoApproachTime_s(200.0, 10.0, 5.0, 1.0, 2.0), 2.5 + 181.25 / 5.0, 1e-9);
  // The line comes during the speed change: from rest at 1 m/s^2 over 8 m takes 4 s.
  EXPECT_NEAR(ecoApproachTime_s(8.0, 0.0, 20.0, 1.0, 2.0), 4.0, 1e-9);
}

TEST(EcoApproachTime, NonIncreasingInCruiseSpeed) {
  for (double v0 : {0.0, 5.0, 12.0}) {
    double last = INFINITY;
    for (double vc = 1.0; vc <= 20.0; vc += 0.5) {
      const double t = ecoApproachTime_s(150.0, v0, vc, 1.5, 1.0);
      EXPECT_LE(t, last + 1e-9) << "v0 " << v0 << " vc " << vc;
      last = t;
    }
  }
}

ControlInput approaching(double dist_to_line_m, double v_mps, double green_start_s, double green_end_s) {
  ControlInput in;
  in.t_s = 100.0;
  in.distance_m = 500.0 - dist_to_line_m;
  in.ego.speed_mps = v_mps;
  SignalWindows w;
  w.tls_id = "tl";
  w.route_signal_id = 0;
  w.distance_m = dist_to_line_m;
  w.state_now = green_start_s <= in.t_s ? 'G' : 'r';
  w.green.push_back({green_start_s, green_end_s});
  in.signals.push_back(w);
  return in;
}

TEST(EcoApproach, SlowsToMeetTheGreenStart) {
  EcoApproachOptions o;
  o.range_m = 300.0;
  o.margin_s = 1.0;
  const RouteGeometry g = oneSignalRoad();
  auto ctl = makeEcoApproachController(g, o);
  // 200 m at 15 m/s would arrive at 113.3 s; the green starts at 125 s: a cruise arriving at 126 s.
  const ControlOutput out = ctl->step(approaching(200.0, 15.0, 125.0, 200.0));
  EXPECT_LT(out.v_target_mps, 15.0);
  EXPECT_NEAR(100.0 + ecoApproachTime_s(200.0, 15.0, out.v_target_mps, o.accel_mps2, o.decel_mps2), 126.0, 1e-3);
  EXPECT_LT(out.speed_cmd_mps, 15.0);
  EXPECT_TRUE(out.filter.empty());
}

TEST(EcoApproach, KeepsTheLimitThroughAGreen) {
  const RouteGeometry g = oneSignalRoad();
  auto ctl = makeEcoApproachController(g, EcoApproachOptions{});
  const ControlOutput out = ctl->step(approaching(200.0, 15.0, 50.0, 200.0));
  EXPECT_DOUBLE_EQ(out.v_target_mps, 15.0);
  EXPECT_NEAR(out.speed_cmd_mps, 15.0, 1e-9);
}

TEST(EcoApproach, StopsWhenNoGreenCanBeMet) {
  EcoApproachOptions o;
  o.v_min_mps = 6.0;
  const RouteGeometry g = oneSignalRoad();
  auto ctl = makeEcoApproachController(g, o);
  // 20 m from the line; the green starts in 60 s: even slowing to 6 m/s the car is there in under 3 s. It
  // brakes at decel_mps2 to stop at the line.
  const ControlOutput out = ctl->step(approaching(20.0, 10.0, 160.0, 200.0));
  EXPECT_LT(out.speed_cmd_mps, 10.0 - 0.5 * o.decel_mps2 * 0.1);
  EXPECT_NEAR(out.speed_cmd_mps, stoppingSpeed(20.0 - 0.5, o.decel_mps2, 0.1), 1e-9);
}

TEST(EcoApproach, RejectsBadOptionsNamingThem) {
  EcoApproachOptions o;
  o.v_min_mps = 0.0;
  try {
    checkEcoApproachOptions(o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--eco-min-speed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eco::cosim
