// Integration test of the SUMO bridge on tests/data/cosim_straight: a 1 km straight road W -> E with one
// fixed-time signal (60 s cycle, offset 10 s) at ~493 m, a junction with 11.2 m internal lanes, +2 % grade
// after the signal, and a leader at 8 m/s. Checks, over libsumo and libtraci:
//  - the route geometry (length, signal position and link, grade, limits) and the distance coordinate
//    against SUMO's odometer, internal lane included;
//  - the SPaT forecast made at one instant against the states SUMO then shows for 80 s;
//  - the leader reading against SUMO's positions, the lane beside and a lane-change request;
//  - red-light violations only in strict mode; a dead TraCI port gives a fatal error.
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "cosim/libsumo_sim.hpp"
#include "cosim/route_geometry.hpp"
#include "cosim/spat_forecast.hpp"
#include "cosim/traci_sim.hpp"

namespace eco::cosim {
namespace {

const std::string kCfg = std::string(ECO_COSIM_TEST_NET_DIR) + "/straight.sumocfg";

SimStartSpec spec() {
  SimStartSpec s;
  s.sumocfg_path = kCfg;
  s.seed = 1;
  return s;
}

// Start, warm up 5 s (the leader goes first), insert the ego, step until it is in.
void startWithEgo(TrafficSim& sim, double warmup_s = 5.0) {
  sim.start(spec());
  while (sim.time_s() < warmup_s - 1e-9) sim.step();
  EgoSpec e;
  e.route_id = "ego_route";
  e.type_id = "ego";
  e.depart_lane = "0";
  sim.insertEgo(e);
  for (int k = 0; k < 50 && !sim.egoInNetwork(); ++k) sim.step();
  ASSERT_TRUE(sim.egoInNetwork());
}

TEST(CosimSumo, RouteGeometryOfTheTestNetwork) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim);
  const auto g = buildRouteGeometry(*sim, sim->egoRouteEdges(), 10.0);
  ASSERT_EQ(g.spans.size(), 3u);  // WJ_0, :J_1_0, JE_0
  EXPECT_TRUE(g.spans[1].internal);
  EXPECT_NEAR(g.spans[1].length_m, 11.2, 0.05);
  EXPECT_NEAR(g.length_m, 492.8 + 11.2 + 496.1, 0.1);
  ASSERT_EQ(g.signals.size(), 1u);
  EXPECT_EQ(g.signals[0].tls_id, "J");
  EXPECT_EQ(g.signals[0].link_index, 1);
  EXPECT_NEAR(g.signals[0].position_m, 492.8, 0.05);
  EXPECT_TRUE(g.stop_signs.empty());
  EXPECT_NEAR(g.gradeAt(200.0), 0.0, 1e-6);
  EXPECT_NEAR(g.gradeAt(800.0), 0.02, 0.001);
  EXPECT_NEAR(g.speedLimitAt(100.0), 13.89, 1e-6);
  EXPECT_NEAR(g.speedLimitAt(800.0), 19.44, 1e-6);
  EXPECT_LE(g.speedLimitAt(498.0), 19.44 + 1e-6);  // internal lane capped at its faster neighbour
  const auto route = eco::route::buildRoute(g.toRouteSpec("straight", 10.0));
  EXPECT_EQ(route.feature[route.stationOf(492.8f)], eco::route::Feature::kSignal);
  EXPECT_THROW(buildRouteGeometry(*sim, {"WJ", "JS"}), std::invalid_argument);  // not connected
  EXPECT_THROW(buildRouteGeometry(*sim, {"WJ", "XX"}), std::invalid_argument);  // not in the network
  sim->close();
}

TEST(CosimSumo, LeaderReadingMatchesSumoPositions) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim);
  const auto l = sim->leader(100.0);
  ASSERT_TRUE(l.present);
  EXPECT_EQ(l.id, "lead");
  EXPECT_NEAR(l.speed_mps, libsumo::Vehicle::getSpeed("lead"), 1e-9);
  const double expected_gap = libsumo::Vehicle::getLanePosition("lead") - libsumo::Vehicle::getLength("lead") -
                              libsumo::Vehicle::getLanePosition("ego");
  EXPECT_NEAR(l.gap_m, expected_gap, 1e-6);
  EXPECT_FALSE(sim->leader(expected_gap - 5.0).present);
  sim->close();
}

// The lane beside: on lane 0 of the two-lane arterial the left lane is usable and empty (the leader keeps to
// lane 0), the right one does not exist; asked for the left lane, SUMO moves the ego there and the leader of
// lane 0 is then the right lane's.
TEST(CosimSumo, NeighborLaneAndLaneChangeRequest) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim);
  const NeighborLane left = sim->neighborLane(1, 200.0);
  EXPECT_TRUE(left.usable);
  EXPECT_FALSE(left.leader.present);
  EXPECT_FALSE(sim->neighborLane(-1, 200.0).usable);
  ASSERT_TRUE(sim->leader(200.0).present);
  sim->changeEgoLane(1, 3.0);
  for (int k = 0; k < 50 && libsumo::Vehicle::getLaneIndex("ego") == 0; ++k) sim->step();
  EXPECT_EQ(libsumo::Vehicle::getLaneIndex("ego"), 1);
  const NeighborLane right = sim->neighborLane(-1, 200.0);
  EXPECT_TRUE(right.usable);
  ASSERT_TRUE(right.leader.present);
  EXPECT_EQ(right.leader.id, "lead");
  EXPECT_NEAR(right.leader.gap_m, libsumo::Vehicle::getLanePosition("lead") - libsumo::Vehicle::getLength("lead") -
                                      libsumo::Vehicle::getLanePosition("ego"), 1e-6);
  EXPECT_FALSE(sim->neighborLane(1, 200.0).usable);
  EXPECT_FALSE(sim->leader(200.0).present);
  sim->close();
}

// The forecast made at one instant, for a car that stands still far from the line (so yellow is red),
// against SUMO's states for the next 80 s. Fixed-time, so it must be exact up to the step granularity.
void checkForecastAgainstSumo(TrafficSim& sim) {
  sim.setEgoSpeed(0.0);
  sim.step();
  const auto ahead = sim.signalsAhead(1000.0);
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_EQ(ahead[0].tls_id, "J");
  EXPECT_EQ(ahead[0].program.type, SignalProgramType::kFixedTime);
  ASSERT_EQ(ahead[0].program.phases.size(), 6u);
  SpatOptions o;
  o.horizon_s = 80.0;
  const double t0 = sim.time_s();
  const auto w = forecastSignal(ahead[0].program, ahead[0].link_index, t0, ahead[0].distance_m, 0.0, o);
  ASSERT_FALSE(w.green.empty());
  int checked = 0, mismatches = 0;
  while (sim.time_s() < t0 + 80.0 - 1e-9) {
    sim.step();
    const auto now = sim.signalsAhead(1000.0);
    ASSERT_EQ(now.size(), 1u);
    // SUMO's state read after step k is the state during step k, i.e. over [t - dt, t).
    const double t_mid = sim.time_s() - 0.5 * sim.stepLength_s();
    if (isGreenAt(w, t_mid) != isGreenState(now[0].state)) ++mismatches;
    ++checked;
  }
  EXPECT_EQ(mismatches, 0) << "of " << checked << " steps";
}

TEST(CosimSumo, SpatForecastMatchesWhatSumoThenShows) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim, 5.0);
  checkForecastAgainstSumo(*sim);
  sim->close();
  // And from another phase of the cycle.
  auto sim2 = makeLibsumoSim();
  startWithEgo(*sim2, 37.3);
  checkForecastAgainstSumo(*sim2);
  sim2->close();
}

// SUMO's own driver drives the ego to the end: the route coordinate follows SUMO's odometer everywhere,
// on the internal lane too, and SUMO's driver never runs the red.
TEST(CosimSumo, DistanceCoordinateFollowsTheOdometerThroughTheJunction) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim);
  const auto g = buildRouteGeometry(*sim, sim->egoRouteEdges());
  auto dist = [&](const EgoState& s) { return g.distanceOf(s.route_index, s.lane_id, s.lane_pos_m); };
  const EgoState s0 = sim->egoState();
  const double offset = dist(s0) - s0.odometer_m;
  bool saw_internal = false;
  double max_err = 0.0, last = -1.0;
  int red = 0, collisions = 0;
  while (sim->egoInNetwork() && sim->time_s() < 300.0) {
    sim->step();
    red += static_cast<int>(sim->lastEvents().ego_red_light.size());
    collisions += static_cast<int>(sim->lastEvents().collisions.size());
    if (!sim->egoInNetwork()) break;
    const EgoState s = sim->egoState();
    if (!s.lane_id.empty() && s.lane_id[0] == ':') saw_internal = true;
    max_err = std::max(max_err, std::fabs(dist(s) - (s.odometer_m + offset)));
    EXPECT_GE(dist(s), last - 1e-9) << "t " << sim->time_s() << " lane " << s.lane_id;
    last = dist(s);
    if (dist(s) > 600.0) {
      EXPECT_NEAR(s.grade, 0.02, 0.002);
    }
  }
  EXPECT_TRUE(sim->egoArrived());
  EXPECT_TRUE(saw_internal);
  EXPECT_LT(max_err, 0.01);
  EXPECT_GT(last, 990.0);
  EXPECT_EQ(red, 0);
  EXPECT_EQ(collisions, 0);
  sim->close();
}

// A command through the red: SUMO's checks stop the car in the default mode; in strict mode it runs the
// red and the bridge counts it.
TEST(CosimSumo, RedLightViolationsOnlyInStrictMode) {
  for (const int mode : {kSpeedModeDefault, kSpeedModeStrict}) {
    auto sim = makeLibsumoSim();
    // Warm-up 20 s: the ego reaches the line (~36 s later) in the red of the cycle.
    startWithEgo(*sim, 20.0);
    sim->setEgoSpeedMode(mode);
    int red = 0;
    while (sim->egoInNetwork() && sim->time_s() < 120.0) {
      sim->setEgoSpeed(12.0);
      sim->step();
      red += static_cast<int>(sim->lastEvents().ego_red_light.size());
    }
    if (mode == kSpeedModeStrict) {
      EXPECT_EQ(red, 1);
    } else {
      EXPECT_EQ(red, 0);
    }
    sim->close();
  }
}

TEST(CosimSumo, TwoLibsumoSimsAtOnceAreRefused) {
  auto a = makeLibsumoSim();
  a->start(spec());
  auto b = makeLibsumoSim();
  EXPECT_THROW(b->start(spec()), SimFatalError);
  a->close();
}

// libtraci next to libsumo in one process: a launched SUMO server and the embedded one, in lockstep, see
// the same ego and the same forecast.
TEST(CosimSumo, TraciAndLibsumoAgreeInOneProcess) {
  auto emb = makeLibsumoSim();
  auto tra = makeTraciSim();
  startWithEgo(*emb);
  startWithEgo(*tra);
  EXPECT_DOUBLE_EQ(emb->time_s(), tra->time_s());
  const auto ge = buildRouteGeometry(*emb, emb->egoRouteEdges());
  const auto gt = buildRouteGeometry(*tra, tra->egoRouteEdges());
  EXPECT_NEAR(ge.length_m, gt.length_m, 1e-6);
  EXPECT_NEAR(ge.gradeAt(800.0), gt.gradeAt(800.0), 1e-9);
  for (int k = 0; k < 400 && emb->egoInNetwork(); ++k) {
    emb->step();
    tra->step();
    ASSERT_EQ(emb->egoInNetwork(), tra->egoInNetwork());
    if (!emb->egoInNetwork()) break;
    const auto se = emb->egoState(), st = tra->egoState();
    ASSERT_NEAR(se.odometer_m, st.odometer_m, 1e-6) << "t " << emb->time_s();
    ASSERT_EQ(se.lane_id, st.lane_id);
    const auto ae = emb->signalsAhead(1000.0), at = tra->signalsAhead(1000.0);
    ASSERT_EQ(ae.size(), at.size());
    if (!ae.empty()) {
      EXPECT_EQ(ae[0].state, at[0].state);
      EXPECT_NEAR(ae[0].program.time_to_next_switch_s, at[0].program.time_to_next_switch_s, 1e-6);
    }
  }
  emb->close();
  tra->close();
}

// The state the bridge reports from its subscriptions is SUMO's of the same step, asked directly: from the
// ego's first step in the network (read value by value) to its last.
TEST(CosimSumo, SubscribedStateIsSumosStateOfTheStep) {
  auto sim = makeLibsumoSim();
  startWithEgo(*sim);
  int checked = 0;
  for (int k = 0; k < 5000 && sim->egoInNetwork(); ++k) {
    const EgoState s = sim->egoState();
    ASSERT_DOUBLE_EQ(sim->time_s(), libsumo::Simulation::getTime());
    ASSERT_DOUBLE_EQ(s.speed_mps, libsumo::Vehicle::getSpeed("ego")) << "t " << sim->time_s();
    ASSERT_DOUBLE_EQ(s.odometer_m, libsumo::Vehicle::getDistance("ego"));
    ASSERT_DOUBLE_EQ(s.lane_pos_m, libsumo::Vehicle::getLanePosition("ego"));
    ASSERT_EQ(s.lane_id, libsumo::Vehicle::getLaneID("ego"));
    ASSERT_EQ(s.route_index, libsumo::Vehicle::getRouteIndex("ego"));
    ASSERT_DOUBLE_EQ(s.speed_without_traci_mps, libsumo::Vehicle::getSpeedWithoutTraCI("ego"));
    const SignalProgram p = sim->signalProgram("J");
    ASSERT_EQ(p.current_phase, libsumo::TrafficLight::getPhase("J"));
    ASSERT_EQ(p.program_id, libsumo::TrafficLight::getProgram("J"));
    ASSERT_DOUBLE_EQ(p.time_to_next_switch_s, libsumo::TrafficLight::getNextSwitch("J") - sim->time_s());
    sim->setEgoSpeed(k % 200 < 100 ? 12.0 : 6.0);  // a changing speed, so a stale value would show
    sim->step();
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_TRUE(sim->egoArrived());
  sim->close();
}

TEST(CosimSumo, TraciPortNobodyListensOnIsFatal) {
  auto tra = makeTraciSim();
  SimStartSpec s;
  s.port = 1;  // privileged and unused
  s.connect_retries = 1;
  try {
    tra->start(s);
    FAIL() << "connected to port 1";
  } catch (const SimFatalError& e) {
    EXPECT_NE(std::string(e.what()).find("localhost:1"), std::string::npos) << e.what();
  }
}

TEST(CosimSumo, MissingConfigIsFatalAndNamed) {
  auto sim = makeLibsumoSim();
  SimStartSpec s = spec();
  s.sumocfg_path = "/nonexistent/x.sumocfg";
  try {
    sim->start(s);
    FAIL();
  } catch (const SimFatalError& e) {
    EXPECT_NE(std::string(e.what()).find("x.sumocfg"), std::string::npos) << e.what();
  }
  // The failed start released libsumo for the next one.
  auto ok = makeLibsumoSim();
  EXPECT_NO_THROW(ok->start(spec()));
  ok->close();
}

}  // namespace
}  // namespace eco::cosim

namespace eco::cosim {
namespace {

// On the urban corridor with heavy traffic (detectors extend the actuated greens): forecasts made every
// 3 s for every link of every signal must hold against what SUMO then shows: exact for fixed-time
// signals, and for the actuated TL16 and TL19 green only where SUMO is green in the robust reading, and wrong
// at most as often as the chance-constrained reading allows (5 % at each bound) with nothing learned. SUMO's
// state read after a step is the state during that step, [t - dt, t); the forecast is checked at mid-step.
TEST(CosimSumo, SpatForecastHoldsOnUrbanFixedAndActuated) {
  const std::string cfg = std::string(ECO_BINARY_DIR) + "/sumo_networks/urban/urban.sumocfg";
  auto sim = makeLibsumoSim();
  SimStartSpec s;
  s.sumocfg_path = cfg;
  s.extra_args = {"--route-files", std::string(ECO_BINARY_DIR) + "/sumo_networks/urban/urban.heavy.rou.xml"};
  sim->start(s);
  struct Made {
    SignalWindows w, chance;
    double made_s;
    bool actuated;
  };
  std::vector<Made> made;
  SpatOptions o;
  o.horizon_s = 80.0;
  o.chance = false;
  SpatOptions oc = o;
  oc.chance = true;
  long checked_fixed = 0, checked_actuated_green = 0, wrong_fixed = 0, wrong_actuated = 0, leads_seen = 0;
  long checked_chance = 0, wrong_chance = 0;
  const auto ids = sim->signalIds();
  while (sim->time_s() < 600.0) {
    sim->step();
    const double t = sim->time_s();
    const double t_mid = t - 0.5 * sim->stepLength_s();
    std::map<std::string, std::string> state;
    for (const auto& id : ids) {
      const SignalProgram p = sim->signalProgram(id);
      state[id] = p.phases[p.current_phase].state;
    }
    // Forecasts whose horizon is over are done.
    made.erase(std::remove_if(made.begin(), made.end(), [&](const Made& m) { return t_mid >= m.made_s + o.horizon_s; }),
               made.end());
    for (const auto& m : made) {
      const char c = state[m.w.tls_id][m.w.link_index];
      const bool green_fc = isGreenAt(m.w, t_mid);
      if (m.actuated) {
        checked_actuated_green += green_fc ? 1 : 0;
        wrong_actuated += green_fc && !isGreenState(c) ? 1 : 0;
        const bool green_chance = isGreenAt(m.chance, t_mid);
        checked_chance += green_chance ? 1 : 0;
        wrong_chance += green_chance && !isGreenState(c) ? 1 : 0;
      } else {
        ++checked_fixed;
        if (green_fc != isGreenState(c)) ++wrong_fixed;
      }
    }
    if (std::fmod(t + 1e-6, 3.0) < 0.1 && t < 520.0) {
      for (const auto& id : ids) {
        SignalProgram p = sim->signalProgram(id);
        // No car passes these links' detectors on the forecast's account: the message's windows alone (the
        // car's own extension holds only for a car that does, spat_forecast.hpp).
        if (p.type == SignalProgramType::kActuated) {
          for (const double lead_s : p.detector_lead_s) leads_seen += lead_s > 1.5 && lead_s < 2.5 ? 1 : 0;
          EXPECT_DOUBLE_EQ(p.max_gap_s, 3.0) << id;
        }
        p.detector_lead_s.clear();
        for (int link = 0; link < static_cast<int>(p.phases[0].state.size()); ++link) {
          made.push_back(Made{forecastSignal(p, link, t, 500.0, 0.0, o), forecastSignal(p, link, t, 500.0, 0.0, oc), t,
                              p.type != SignalProgramType::kFixedTime});
        }
      }
    }
  }
  sim->close();
  std::printf("fixed-time checks %ld (wrong %ld); actuated green checks %ld (wrong %ld), chance %ld (wrong %ld)\n",
              checked_fixed, wrong_fixed, checked_actuated_green, wrong_actuated, checked_chance, wrong_chance);
  EXPECT_GT(leads_seen, 0) << "the actuated programs' own loops, 2 s (detector-gap) before their lines";
  EXPECT_GT(checked_fixed, 100000);
  EXPECT_GT(checked_actuated_green, 10000);
  EXPECT_EQ(wrong_fixed, 0) << "of " << checked_fixed;
  EXPECT_EQ(wrong_actuated, 0) << "of " << checked_actuated_green;
  EXPECT_GT(checked_chance, 10000);
  EXPECT_LE(wrong_chance, 0.05 * checked_chance);
}

}  // namespace
}  // namespace eco::cosim
