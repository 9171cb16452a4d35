// The lane choice's rule (cosim/runner/lane_choice.hpp) on scenes built by hand, and on the scripted road
// with a passing lane through the sim's own queries.
#include <gtest/gtest.h>

#include "cosim/route_geometry.hpp"
#include "cosim/runner/lane_choice.hpp"
#include "cosim/scripted_sim.hpp"
#include "scripted_roads.hpp"

namespace eco::cosim {
namespace {

LeaderInfo car(double gap_m, double speed_mps) {
  LeaderInfo l;
  l.present = true;
  l.id = "car";
  l.gap_m = gap_m;
  l.speed_mps = speed_mps;
  return l;
}

// At 10 m/s behind a car at 10 m/s, 30 m ahead, on a 17.9 m/s road far from any junction; both lanes free.
LaneScene heldScene() {
  LaneScene s;
  s.t_s = 100.0;
  s.speed_mps = 10.0;
  s.limit_mps = 17.9;
  s.leader = car(30.0, 10.0);
  s.left.usable = true;
  s.right.usable = true;
  return s;
}

TEST(LaneChoice, AsksForTheFreeLaneOnTheLeftFirst) {
  LaneChoice c{LaneChoiceOptions{}};
  EXPECT_EQ(c.decide(heldScene()), 1);
}

TEST(LaneChoice, StaysWhereTheLeaderDoesNotHoldTheCar) {
  LaneChoice c{LaneChoiceOptions{}};
  LaneScene s = heldScene();
  s.leader.speed_mps = 16.5;  // within 2 m/s of the limit
  EXPECT_EQ(c.decide(s), 0);
  s = heldScene();
  s.leader.gap_m = 120.0;  // beyond the 100 m range
  EXPECT_EQ(c.decide(s), 0);
  s = heldScene();
  s.leader = LeaderInfo{};
  EXPECT_EQ(c.decide(s), 0);
}

TEST(LaneChoice, TakesTheRightLaneWhenTheLeftIsNoFaster) {
  LaneChoice c{LaneChoiceOptions{}};
  LaneScene s = heldScene();
  s.left.leader = car(50.0, 11.0);  // only 1 m/s faster: below the 1.5 m/s gain
  EXPECT_EQ(c.decide(s), -1);
  LaneChoice c2{LaneChoiceOptions{}};
  s.right.leader = car(20.0, 17.0);  // faster and nearer than the own leader, but 2 s ahead
  EXPECT_EQ(c2.decide(s), -1);
  LaneChoice c4{LaneChoiceOptions{}};
  s.right.leader = car(7.0, 17.0);  // within 3 m + 0.5 s: no room to move in ahead of it
  EXPECT_EQ(c4.decide(s), 0);
  LaneChoice c5{LaneChoiceOptions{}};
  s.right.leader = car(-2.0, 17.0);  // beside the car
  EXPECT_EQ(c5.decide(s), 0);
  LaneChoice c3{LaneChoiceOptions{}};
  s.right.usable = false;
  s.right.leader = LeaderInfo{};
  EXPECT_EQ(c3.decide(s), 0);
}

TEST(LaneChoice, NotNearAJunctionNotInAQueueAndNotTooOften) {
  LaneChoice c{LaneChoiceOptions{}};
  LaneScene s = heldScene();
  s.junction_ahead_m = 60.0;
  EXPECT_EQ(c.decide(s), 0);
  s = heldScene();
  s.speed_mps = 3.0;
  EXPECT_EQ(c.decide(s), 0);
  s = heldScene();
  s.red_ahead_m = 95.0;  // a red line across both lanes within the range
  EXPECT_EQ(c.decide(s), 0);
  s = heldScene();
  EXPECT_EQ(c.decide(s), 1);
  s.t_s += 9.0;  // within hold_s (10 s) of the request
  EXPECT_EQ(c.decide(s), 0);
  s.t_s += 1.5;
  EXPECT_EQ(c.decide(s), 1);
  LaneChoiceOptions off;
  off.enabled = false;
  LaneChoice none{off};
  EXPECT_EQ(none.decide(heldScene()), 0);
}

// Through the sim: on the scripted road's passing lane the request is made and carried out, and the slow
// car ahead is no longer the ego's leader.
TEST(LaneChoice, ChangesToThePassingLaneOfTheScriptedRoad) {
  ScriptedTrafficSim sim(test::slowCarRoad(60.0, 9.0));
  sim.start(SimStartSpec{});
  const RouteGeometry g = buildRouteGeometry(sim, sim.routeEdges("ego_route"));
  EgoSpec e;
  e.route_id = "ego_route";
  e.depart_speed_mps = 12.0;
  sim.insertEgo(e);
  sim.step();
  LaneChoice c{LaneChoiceOptions{}};
  const EgoState s = sim.egoState();
  const LeaderInfo lead = sim.leader(150.0);
  ASSERT_TRUE(lead.present);
  EXPECT_EQ(chooseLane(sim, g, s.distance_m, s, lead, &c), 1);
  EXPECT_EQ(sim.egoLane(), 1);
  EXPECT_FALSE(sim.leader(150.0).present);
  EXPECT_TRUE(sim.neighborLane(-1, 150.0).leader.present);
  EXPECT_FALSE(sim.neighborLane(1, 150.0).usable);  // no third lane
}

}  // namespace
}  // namespace eco::cosim
