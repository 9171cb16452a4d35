// The scripted traffic sim (no SUMO) and the bridge pieces on top of it: route geometry, the SPaT forecast
// against what the signals then show, leader reading, speed modes and violations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "cosim/route_geometry.hpp"
#include "cosim/scripted_sim.hpp"
#include "cosim/spat_forecast.hpp"

namespace eco::cosim {
namespace {

ScriptedRoad road() {
  ScriptedRoad r;
  r.length_m = 1000.0;
  r.speed_limit_mps = 13.89;
  r.grade = 0.02;
  ScriptedSignal s;
  s.id = "J1";
  s.position_m = 400.0;
  s.phases = {{"G", 30, 30, 30}, {"y", 4, 4, 4}, {"r", 26, 26, 26}};
  s.offset_s = 10.0;
  r.signals.push_back(s);
  r.stop_signs_m = {700.0};
  return r;
}

void startWithEgo(ScriptedTrafficSim& sim) {
  sim.start(SimStartSpec{});
  EgoSpec e;
  e.route_id = "ego_route";
  sim.insertEgo(e);
  sim.step();
  ASSERT_TRUE(sim.egoInNetwork());
}

TEST(ScriptedSim, RouteGeometryFindsSignalsStopSignsGradeAndLimits) {
  ScriptedTrafficSim sim(road());
  sim.start(SimStartSpec{});
  const auto g = buildRouteGeometry(sim, sim.routeEdges("ego_route"), 10.0);
  EXPECT_NEAR(g.length_m, 1000.0, 1e-9);
  ASSERT_EQ(g.signals.size(), 1u);
  EXPECT_EQ(g.signals[0].tls_id, "J1");
  EXPECT_NEAR(g.signals[0].position_m, 400.0, 1e-9);
  ASSERT_EQ(g.stop_signs.size(), 1u);
  EXPECT_NEAR(g.stop_signs[0].position_m, 700.0, 1e-9);
  EXPECT_NEAR(g.gradeAt(123.0), 0.02, 1e-9);
  EXPECT_NEAR(g.speedLimitAt(999.0), 13.89, 1e-9);
  EXPECT_NEAR(g.distanceOf(1, "e1_0", 12.5), 412.5, 1e-9);
  EXPECT_EQ(g.matchSignal("J1", 395.0), 0);
  EXPECT_EQ(g.matchSignal("J1", 300.0), -1);
  EXPECT_NEAR(g.distanceToNextLine_m(150.0), 250.0, 1e-9);  // the signal
  EXPECT_NEAR(g.distanceToNextLine_m(450.0), 250.0, 1e-9);  // the stop sign
  EXPECT_TRUE(std::isinf(g.distanceToNextLine_m(750.0)));
  // The DP's Route builds from it.
  const auto route = eco::route::buildRoute(g.toRouteSpec("scripted", 10.0));
  EXPECT_EQ(route.stations(), 101);
  EXPECT_EQ(route.feature[40], eco::route::Feature::kSignal);
  EXPECT_EQ(route.feature[70], eco::route::Feature::kStopSign);
  EXPECT_NEAR(route.grade_rad[50], std::asin(0.02), 1e-5);
}

TEST(ScriptedSim, BadRoutesAreNamed) {
  ScriptedTrafficSim sim(road());
  sim.start(SimStartSpec{});
  try {
    buildRouteGeometry(sim, {"e0", "nope"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nope' is not in the network"), std::string::npos) << e.what();
  }
  try {
    buildRouteGeometry(sim, {"e0", "e2"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not connected"), std::string::npos) << e.what();
  }
}

TEST(ScriptedSim, OwnDriverStopsAtRedAndStopSignsAndArrives) {
  ScriptedTrafficSim sim(road());
  startWithEgo(sim);
  int red = 0, stops_at_sign = 0;
  bool was_moving = false;
  while (!sim.egoArrived() && sim.time_s() < 600.0) {
    sim.setEgoSpeed(-1.0);
    sim.step();
    red += static_cast<int>(sim.lastEvents().ego_red_light.size());
    if (sim.egoInNetwork()) {
      const auto s = sim.egoState();
      if (was_moving && s.speed_mps < 0.01 && std::fabs(s.distance_m - 700.0) < 2.0) ++stops_at_sign;
      was_moving = s.speed_mps > 0.01;
    }
  }
  EXPECT_TRUE(sim.egoArrived());
  EXPECT_EQ(red, 0);
  EXPECT_EQ(stops_at_sign, 1);
}

TEST(ScriptedSim, StrictModeLetsACommandRunTheRedAndCountsIt) {
  ScriptedRoad r = road();
  r.signals[0].phases = {{"r", 1000, 1000, 1000}, {"G", 10, 10, 10}};  // red all the test long
  r.stop_signs_m.clear();
  ScriptedTrafficSim sim(r);
  startWithEgo(sim);
  sim.setEgoSpeedMode(kSpeedModeStrict);
  int red = 0;
  while (!sim.egoArrived() && sim.time_s() < 300.0) {
    sim.setEgoSpeed(10.0);
    sim.step();
    red += static_cast<int>(sim.lastEvents().ego_red_light.size());
  }
  EXPECT_EQ(red, 1);

  // The same command in the default mode: SUMO's (here: the script's) red-light check wins.
  ScriptedTrafficSim sim2(r);
  startWithEgo(sim2);
  for (int k = 0; k < 1500; ++k) {
    sim2.setEgoSpeed(10.0);
    sim2.step();
    ASSERT_TRUE(sim2.lastEvents().ego_red_light.empty());
  }
  EXPECT_LT(sim2.egoState().distance_m, 400.0);
  EXPECT_NEAR(sim2.egoState().speed_mps, 0.0, 1e-9);
}

TEST(ScriptedSim, LeaderReadingAndFollowingWithoutCollision) {
  ScriptedRoad r = road();
  r.signals.clear();
  r.stop_signs_m.clear();
  r.leader = ScriptedLeader{"lead", 60.0, 6.0, 5.0};
  ScriptedTrafficSim sim(r);
  startWithEgo(sim);
  const auto l0 = sim.leader(100.0);
  ASSERT_TRUE(l0.present);
  EXPECT_NEAR(l0.gap_m, 60.0 + 6.0 * sim.time_s() - 5.0 - sim.egoState().distance_m, 1e-9);
  EXPECT_DOUBLE_EQ(l0.speed_mps, 6.0);
  EXPECT_FALSE(sim.leader(10.0).present);  // out of range
  int collisions = 0;
  for (int k = 0; k < 1200 && sim.egoInNetwork(); ++k) {
    sim.setEgoSpeed(-1.0);
    sim.step();
    collisions += static_cast<int>(sim.lastEvents().collisions.size());
  }
  EXPECT_EQ(collisions, 0);
  const auto l = sim.leader(100.0);
  ASSERT_TRUE(l.present);
  EXPECT_GT(l.gap_m, 2.0);
  EXPECT_NEAR(sim.egoState().speed_mps, 6.0, 0.2);  // caught up and following
}

// Route signals the sim did not report are read from their programs: those not among the known ids and at
// least the minimum distance ahead, with the state the signal shows now.
TEST(ScriptedSim, RouteSignalsBeyondTheReportedOnes) {
  ScriptedRoad r = road();
  r.length_m = 3000.0;
  ScriptedSignal far = r.signals[0];
  far.id = "J2";
  far.position_m = 2500.0;
  far.offset_s = 40.0;
  r.signals.push_back(far);
  ScriptedTrafficSim sim(r);
  startWithEgo(sim);
  const RouteGeometry g = buildRouteGeometry(sim, sim.routeEdges("ego_route"));
  ASSERT_EQ(g.signals.size(), 2u);
  const double d = sim.egoState().distance_m;
  const auto beyond = routeSignalsBeyond(sim, g, d, {g.signals[0].id}, 1000.0);
  ASSERT_EQ(beyond.size(), 1u);
  EXPECT_EQ(beyond[0].tls_id, "J2");
  EXPECT_NEAR(beyond[0].distance_m, g.signals[1].position_m - d, 1e-9);
  const SignalProgram p = sim.signalProgram("J2");
  EXPECT_EQ(beyond[0].state, p.phases[p.current_phase].state[0]);
  EXPECT_EQ(beyond[0].program.current_phase, p.current_phase);
  EXPECT_TRUE(routeSignalsBeyond(sim, g, d, {g.signals[1].id}, 1000.0).empty()) << "J2 known, J1 too near";
  EXPECT_EQ(routeSignalsBeyond(sim, g, d, {}, 0.0).size(), 2u);
}

TEST(ScriptedSim, ForecastMatchesWhatTheSignalThenShows) {
  ScriptedTrafficSim sim(road());
  startWithEgo(sim);
  const auto ahead = sim.signalsAhead(500.0);
  ASSERT_EQ(ahead.size(), 1u);
  const double t0 = sim.time_s();
  SpatOptions o;
  o.horizon_s = 80.0;
  const auto w = forecastSignal(ahead[0].program, ahead[0].link_index, t0, ahead[0].distance_m, 0.0, o);
  for (double dt = 0.05; dt < 80.0; dt += 0.5) {
    const auto p = sim.programAt(road().signals[0], t0 + dt);
    const char st = p.phases[p.current_phase].state[0];
    EXPECT_EQ(isGreenAt(w, t0 + dt), isGreenState(st)) << "t0 + " << dt;
  }
}

}  // namespace
}  // namespace eco::cosim

#include "cosim/runner/controllers.hpp"
#include "cosim/runner/ego_plant.hpp"
#include "cosim/runner/lane_choice.hpp"
#include "mpc/mpc_record.hpp"
#include "scripted_roads.hpp"
#include "params/vehicle_config.hpp"

namespace eco::cosim {
namespace {

// A 50 km/h road with two fixed-time signals: A (green first, 50 s cycle) at a_m, B (red first, 53 s) at b_m.
ScriptedRoad twoSignalRoad(double length_m, double a_m, double b_m) {
  ScriptedRoad r;
  r.length_m = length_m;
  r.speed_limit_mps = 13.89;
  r.signals = {ScriptedSignal{"A", a_m, {{"G", 20, 20, 20}, {"y", 3, 3, 3}, {"r", 27, 27, 27}}, 5.0},
               ScriptedSignal{"B", b_m, {{"r", 25, 25, 25}, {"G", 25, 25, 25}, {"y", 3, 3, 3}}, 0.0}};
  return r;
}

struct ClosedLoopResult {
  bool arrived = false;
  int red = 0, solves = 0, not_met = 0, collisions = 0, lane_requests = 0;
  double soc_min = 1.0, soc_max = 0.0;
  std::vector<double> halts_m;  // where the command fell to 0 from a speed (the car told to stop)
  std::vector<EgoState> trace;  // the car's state after every step
  // the trip times the last corridor solve priced (ControlOutput's; NaN: none)
  double arrival_deadline_s = std::numeric_limits<double>::quiet_NaN();
  double reference_arrival_s = std::numeric_limits<double>::quiet_NaN();
};

// A step's forecast over a span shorter than the bridge's, with the whole span forecast on request, as the
// scenario runner gives dp-mpc its signals (ControlInput::full_span).
struct StepSpan {
  double span_s = 0.0;
  int steps_asking = 0;  // steps at which the whole span was asked for
};

// The signals ahead over options' span, matched to the route.
std::vector<SignalWindows> routeSignals(const std::vector<SignalAhead>& ahead, const RouteGeometry& g, double t_s,
                                        const EgoState& s, const SpatOptions& options) {
  std::vector<SignalWindows> out = forecastSignals(ahead, t_s, s.speed_mps, options);
  for (auto& w : out) w.route_signal_id = g.matchSignal(w.tls_id, s.distance_m + w.distance_m);
  return out;
}

// Drives the scripted road with the dp-mpc controller and the plant adapter in closed loop, in strict speed
// mode (nothing but the controller keeps the car out of the reds), the signals sensed within sensing_m.
// corridor_forecast_s: the bridge's forecast span with the corridor DP on (SpatOptions::horizon_s).
// lanes: the lane choice, asked at every step as the co-simulation does (none: the car keeps its lane).
// step_span: each step's forecast over its span, the bridge's whole span on request (none: the whole span).
ClosedLoopResult driveClosedLoop(const ScriptedRoad& road, mpc::DpMpcConfig o, double corridor_forecast_s,
                                 double sensing_m, LaneChoice* lanes = nullptr, StepSpan* step_span = nullptr) {
  ScriptedTrafficSim sim(road);
  sim.start(SimStartSpec{});
  const RouteGeometry g = buildRouteGeometry(sim, sim.routeEdges("ego_route"));
  const params::VehicleConfig cfg = params::loadConfig(params::defaultVehicleIni());
  o.grid = "coarse";
  o.backend = "cpu-serial";
  o.cache_dir = std::string(ECO_BINARY_DIR) + "/tests/cosim/scripted_cache";
  const float soc_start = cfg.ems.soc_target;
  auto ctl = makeDpMpcController(g, cfg, o, soc_start, corridor_forecast_s);
  EgoPlant plant(cfg, soc_start);
  EgoSpec e;
  e.route_id = "ego_route";
  sim.insertEgo(e);
  sim.step();
  sim.setEgoSpeedMode(kSpeedModeStrict);
  SpatOptions spat;
  spat.horizon_s = o.corridor_dp ? corridor_forecast_s : o.tf_s;
  ClosedLoopResult res;
  double last_cmd_mps = -1.0;
  EgoState s = sim.egoState();
  while (sim.egoInNetwork() && sim.time_s() < 400.0) {
    ControlInput in;
    in.t_s = sim.time_s();
    in.dt_s = sim.stepLength_s();
    in.distance_m = s.distance_m;
    in.ego = s;
    in.leader = sim.leader(150.0);
    const std::vector<SignalAhead> ahead = sim.signalsAhead(sensing_m);
    std::vector<SignalWindows> whole;
    if (step_span) {
      SpatOptions step = spat;
      step.horizon_s = step_span->span_s;
      in.signals = routeSignals(ahead, g, in.t_s, s, step);
      in.signals_until_s = in.t_s + step.horizon_s;
      in.full_span = [&, t_s = in.t_s]() -> const std::vector<SignalWindows>& {
        if (whole.empty()) {
          whole = routeSignals(ahead, g, t_s, s, spat);
          ++step_span->steps_asking;
        }
        return whole;
      };
    } else {
      in.signals = routeSignals(ahead, g, in.t_s, s, spat);
    }
    in.soc = plant.soc();
    const ControlOutput co = ctl->step(in);
    res.solves += co.solved ? 1 : 0;
    if (co.corridor_solved) {
      res.arrival_deadline_s = co.arrival_deadline_s;
      res.reference_arrival_s = co.reference_arrival_s;
    }
    if (co.speed_cmd_mps == 0.0 && last_cmd_mps > 0.0) res.halts_m.push_back(s.distance_m);
    last_cmd_mps = co.speed_cmd_mps;
    sim.setEgoSpeed(co.speed_cmd_mps);
    if (lanes) res.lane_requests += chooseLane(sim, g, s.distance_m, s, in.leader, lanes) != 0 ? 1 : 0;
    const double v0 = s.speed_mps;
    sim.step();
    res.red += static_cast<int>(sim.lastEvents().ego_red_light.size());
    res.collisions += static_cast<int>(sim.lastEvents().collisions.size());
    if (!sim.egoInNetwork()) break;
    s = sim.egoState();
    res.trace.push_back(s);
    const auto po = plant.step(static_cast<float>(v0), static_cast<float>((s.speed_mps - v0) / in.dt_s), 0.0f,
                               static_cast<float>(in.dt_s), co.split);
    res.not_met += po.demand_met ? 0 : 1;
    res.soc_min = std::min<double>(res.soc_min, po.soc);
    res.soc_max = std::max<double>(res.soc_max, po.soc);
  }
  res.arrived = sim.egoArrived();
  return res;
}

// The dp-mpc controller in closed loop: it arrives, runs no red, keeps the SoC in its window, and the plant
// delivers what the sim drove.
TEST(ScriptedSim, DpMpcClosedLoopInStrictMode) {
  mpc::DpMpcConfig o;
  o.corridor_dp = false;  // the route DP's terminal cost alone
  const ClosedLoopResult res = driveClosedLoop(twoSignalRoad(800.0, 250.0, 560.0), o, 0.0, 250.0);
  const params::VehicleConfig cfg = params::loadConfig(params::defaultVehicleIni());
  EXPECT_TRUE(res.arrived);
  EXPECT_EQ(res.red, 0);
  EXPECT_GT(res.solves, 40);
  EXPECT_LE(res.not_met, 5);
  EXPECT_GE(res.soc_min, cfg.vehicle.soc_min);
  EXPECT_LE(res.soc_max, cfg.vehicle.soc_max);
}

// The reference trip on a road of two fixed-time signals, from rest (98.6 s, slower than the fastest trip by more
// than 5 %, so it applies): the deadline the corridor DP prices is its trip plus the tolerance after the first
// corridor solve, and the controller reports both; without it (none) no trip time is priced.
TEST(ScriptedSim, TheReferenceTripSetsTheDeadline) {
  mpc::DpMpcConfig o;
  o.reference_tolerance = 0.05;
  const ScriptedRoad road = twoSignalRoad(800.0, 250.0, 560.0);
  const ClosedLoopResult res = driveClosedLoop(road, o, 600.0, 1000.0);
  EXPECT_TRUE(res.arrived);
  EXPECT_EQ(res.red, 0);
  std::printf("reference %.2f s, deadline %.2f s\n", res.reference_arrival_s, res.arrival_deadline_s);
  ASSERT_TRUE(std::isfinite(res.reference_arrival_s));
  EXPECT_GT(res.arrival_deadline_s, res.reference_arrival_s);
  EXPECT_LT(res.arrival_deadline_s - res.reference_arrival_s, 0.06 * res.reference_arrival_s);
  o.reference_tolerance = -1.0;
  const ClosedLoopResult none = driveClosedLoop(road, o, 600.0, 1000.0);
  EXPECT_TRUE(std::isnan(none.reference_arrival_s));
  EXPECT_TRUE(std::isnan(none.arrival_deadline_s));
}

// A stop sign is served once: the car is told to stop at its line once, then creeps over it and leaves
// without being stopped again (planned from before the line at every step it moves, it would be).
TEST(ScriptedSim, DpMpcStopsOnceAtAStopSign) {
  mpc::DpMpcConfig o;
  o.corridor_dp = false;
  const ClosedLoopResult res = driveClosedLoop(road(), o, 0.0, 250.0);
  EXPECT_TRUE(res.arrived);
  EXPECT_EQ(res.red, 0);
  const auto at_sign = std::count_if(res.halts_m.begin(), res.halts_m.end(),
                                     [](double x_m) { return std::fabs(x_m - 700.0) < 5.0; });
  EXPECT_EQ(at_sign, 1) << res.halts_m.size() << " halts in all";
}

// Behind a leader slower than the DP's lowest moving speed, the stop planned at a stop sign is closed up at a
// driver's pace, not glided into over the plan's last step (2 m/s over 10 m: 10 s).
TEST(ScriptedSim, DpMpcClosesUpToAStopSignFromACrawl) {
  ScriptedRoad r = road();
  r.signals.clear();
  r.leader = ScriptedLeader{"lead", 40.0, 2.0, 5.0};
  mpc::DpMpcConfig o;
  o.corridor_dp = false;
  const ClosedLoopResult res = driveClosedLoop(r, o, 0.0, 250.0);
  double t_10m = -1.0, t_stand = -1.0;
  for (size_t k = 0; k < res.trace.size(); ++k) {
    const EgoState& e = res.trace[k];
    if (t_10m < 0.0 && e.distance_m >= 690.0) t_10m = 0.1 * static_cast<double>(k);
    if (t_10m >= 0.0 && e.speed_mps < 0.01 && e.distance_m > 695.0) {
      t_stand = 0.1 * static_cast<double>(k);
      break;
    }
  }
  ASSERT_GE(t_10m, 0.0);
  ASSERT_GE(t_stand, 0.0) << "no standstill at the stop sign";
  EXPECT_LT(t_stand - t_10m, 6.3) << "5.1 s closed up, 7.4 s glided";
}

// Between a station and its signal's line a few metres on (line 254.5 m, station 250 m) the car is still before
// that station: the speed profile aims at the line. Aimed at the station behind the car, it re-aimed the plan's
// speed change over 0.3 m, a one-step brake at such a line; here the car slows through a green for a stop sign
// 45 m on.
TEST(ScriptedSim, DpMpcCrossesAGreenLineBeyondItsStationWithoutABrake) {
  ScriptedRoad r;
  r.length_m = 600.0;
  r.speed_limit_mps = 13.89;
  r.signals = {ScriptedSignal{"A", 254.5, {{"G", 300, 300, 300}, {"y", 3, 3, 3}, {"r", 27, 27, 27}}, 0.0}};
  r.stop_signs_m = {300.0};
  mpc::DpMpcConfig o;
  o.corridor_dp = false;
  const ClosedLoopResult res = driveClosedLoop(r, o, 0.0, 250.0);
  ASSERT_TRUE(res.arrived);
  double hardest_mps2 = 0.0, at_m = 0.0;
  for (size_t k = 1; k < res.trace.size(); ++k) {
    const double a_mps2 = (res.trace[k].speed_mps - res.trace[k - 1].speed_mps) / 0.1;
    if (res.trace[k].distance_m > 245.0 && res.trace[k].distance_m < 260.0 && a_mps2 < hardest_mps2) {
      hardest_mps2 = a_mps2;
      at_m = res.trace[k].distance_m;
    }
  }
  EXPECT_GT(hardest_mps2, -2.5) << "braked at " << hardest_mps2 << " m/s^2 at " << at_m << " m";
}

// Behind a car at 8 m/s on a 17.9 m/s road with a free lane beside, the lane choice takes the car past it;
// without it the car follows all the way.
TEST(ScriptedSim, DpMpcPassesASlowCarOnTheLaneBeside) {
  const ScriptedRoad r = test::slowCarRoad(80.0, 8.0);
  mpc::DpMpcConfig o;
  o.corridor_dp = false;
  LaneChoice lanes{LaneChoiceOptions{}};
  const ClosedLoopResult passed = driveClosedLoop(r, o, 0.0, 250.0, &lanes);
  const ClosedLoopResult followed = driveClosedLoop(r, o, 0.0, 250.0);
  ASSERT_TRUE(passed.arrived);
  EXPECT_EQ(passed.collisions, 0);
  EXPECT_EQ(followed.collisions, 0);
  EXPECT_GE(passed.lane_requests, 1);
  // The slow car reaches the road's end at (1500 - 80) / 8 = 177.5 s.
  EXPECT_LT(passed.trace.size() * 0.1, 150.0) << "the car did not pass";
  EXPECT_TRUE(!followed.arrived || followed.trace.size() * 0.1 > 170.0) << "without the lane choice it followed";
}

// With the corridor DP, a fixed-time signal beyond the sensing range at the start (SUMO reports about 3 km
// ahead) is counted open at first, and the corridor DP is solved again as soon as it is reported: the MPC
// record holds a later corridor solve with that signal's windows known.
TEST(ScriptedSim, CorridorDpIsSolvedAgainWhenASignalIsFirstReported) {
  mpc::DpMpcConfig o;
  o.corridor_dp = true;
  o.record_path = std::string(ECO_BINARY_DIR) + "/tests/cosim/scripted_corridor.mpc";
  const ClosedLoopResult res = driveClosedLoop(twoSignalRoad(1000.0, 200.0, 800.0), o, 600.0, 300.0);
  EXPECT_TRUE(res.arrived);
  EXPECT_EQ(res.red, 0);
  mpcrec::Header h;
  std::vector<mpcrec::Solve> solves;
  mpcrec::read(o.record_path, &h, &solves);
  std::vector<mpcrec::CorridorSolve> corridor;
  for (const auto& sv : solves) corridor.insert(corridor.end(), sv.corridor_before.begin(), sv.corridor_before.end());
  ASSERT_GE(corridor.size(), 2u);
  const auto knownB = [](const mpcrec::CorridorSolve& c) {
    for (const auto& sig : c.signals) {
      if (sig.signal_id == 1) return sig.known_until_s > c.t_s && !sig.green.empty();
    }
    return false;
  };
  EXPECT_FALSE(knownB(corridor.front())) << "B is 800 m ahead at the start, beyond the 300 m sensing range";
  EXPECT_TRUE(std::any_of(corridor.begin(), corridor.end(), knownB)) << "no corridor solve with B's windows";
}

bool sameWindows(const std::vector<eco::route::GreenWindow>& a, const std::vector<eco::route::GreenWindow>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.start_s == y.start_s && x.end_s == y.end_s;
  });
}

// The corridor DP reads the bridge's whole span, the rest of the controller the step's: a step's forecast over
// t_f + 1 s with the whole span forecast only on request (as the scenario runner drives dp-mpc) gives the MPC
// record of the whole span at every step, solve for solve, and the whole span is asked for at the corridor DP's
// solves alone. A corridor DP that read the step's windows would know no green past t_f + 1 s.
TEST(ScriptedSim, CorridorDpReadsTheWholeSpanOnlyWhereItSolves) {
  mpc::DpMpcConfig o;
  o.corridor_dp = true;
  const ScriptedRoad road = twoSignalRoad(1000.0, 200.0, 800.0);
  const std::string dir = std::string(ECO_BINARY_DIR) + "/tests/cosim/";
  o.record_path = dir + "scripted_span_whole.mpc";
  const ClosedLoopResult whole = driveClosedLoop(road, o, 600.0, 300.0);
  o.record_path = dir + "scripted_span_step.mpc";
  StepSpan step{o.tf_s + 1.0};
  const ClosedLoopResult lazy = driveClosedLoop(road, o, 600.0, 300.0, nullptr, &step);
  ASSERT_TRUE(whole.arrived);
  ASSERT_EQ(lazy.trace.size(), whole.trace.size());
  for (size_t k = 0; k < whole.trace.size(); ++k) ASSERT_EQ(lazy.trace[k].speed_mps, whole.trace[k].speed_mps) << k;
  mpcrec::Header h;
  std::vector<mpcrec::Solve> a, b;
  mpcrec::read(dir + "scripted_span_whole.mpc", &h, &a);
  mpcrec::read(dir + "scripted_span_step.mpc", &h, &b);
  ASSERT_EQ(a.size(), b.size());
  int corridor_solves = 0;
  bool reaches_past_step = false;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_eng_nm, b[k].t_eng_nm) << "solve " << k;
    EXPECT_EQ(a[k].v_target_mps, b[k].v_target_mps) << "solve " << k;
    ASSERT_EQ(a[k].in.spat.signals.size(), b[k].in.spat.signals.size()) << "solve " << k;
    for (size_t j = 0; j < a[k].in.spat.signals.size(); ++j) {
      EXPECT_TRUE(sameWindows(a[k].in.spat.signals[j].green, b[k].in.spat.signals[j].green)) << "solve " << k;
    }
    ASSERT_EQ(a[k].corridor_before.size(), b[k].corridor_before.size()) << "solve " << k;
    for (size_t c = 0; c < a[k].corridor_before.size(); ++c) {
      const mpcrec::CorridorSolve &ca = a[k].corridor_before[c], &cb = b[k].corridor_before[c];
      ++corridor_solves;
      EXPECT_EQ(ca.t_s, cb.t_s);
      ASSERT_EQ(ca.signals.size(), cb.signals.size());
      for (size_t j = 0; j < ca.signals.size(); ++j) {
        EXPECT_TRUE(sameWindows(ca.signals[j].green, cb.signals[j].green))
            << "corridor solve at t=" << ca.t_s << ", signal " << j;
        EXPECT_EQ(ca.signals[j].known_until_s, cb.signals[j].known_until_s);
        for (const auto& g : cb.signals[j].green) reaches_past_step |= g.end_s > cb.t_s + step.span_s;
      }
    }
  }
  EXPECT_GE(corridor_solves, 2) << "at the start, and when B is first reported";
  EXPECT_EQ(step.steps_asking, corridor_solves);
  EXPECT_TRUE(reaches_past_step) << "the corridor DP saw no window beyond the step's span";
}

}  // namespace
}  // namespace eco::cosim
