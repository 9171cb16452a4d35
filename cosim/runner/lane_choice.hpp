#pragma once
// Lane choice for the commanded ego (dp-mpc, eco-approach): a change to a neighbouring lane when the car
// ahead holds the ego well below the limit and that lane lets it go faster, in the spirit of MOBIL's
// incentive criterion (Kesting, Treiber and Helbing, "General lane-changing model MOBIL for car-following
// models", Transportation Research Record 1999, 2007) with each lane's expected speed standing for the
// acceleration it allows. SUMO's own lane-change model keeps the changes safe (the request waits for a gap)
// and still makes its strategic and keep-right changes.
//
// Why it is needed: SUMO's speed-gain change compares the safe speeds behind the two lanes' leaders, and a
// car that keeps its planned distance (dp-mpc follows at T_h plus the plan's own margin) has a safe speed at
// the limit in both, so SUMO never moves it past a slow car that its own driver, closing in, overtakes.
// (actuated, medium density, seed 4: dp-mpc followed a 15.2 m/s car at 30-45 m on a 17.9 m/s road for 30 s,
// reached TL03 after its green and lost 77 s against the baseline.)
//
// With u(lane) = min(limit, leader's speed) when a leader is within range_m, else the limit, and u = 0 on
// every lane when a signal within range_m shows red or yellow (its line stands across all lanes, as a
// standing leader would: a car slowing into a queue at a red is not overtaken), the ego asks for the lane d
// (left first, then right) when
//   it moves faster than min_speed_mps, no signal or stop line is within junction_clear_m ahead,
//   u(own) < limit - held_mps                    (the leader holds it),
//   lane d is usable (exists on this edge and continues the route as far as the own lane),
//   u(d) >= u(own) + gain_mps, and lane d's leader is no nearer than the own one or leaves room to move in
//   ahead of it (gap >= s_0 + T_min v, the standstill gap and the shortest headway the leader constraint
//   accepts after a cut-in, mpc::FollowRule: a stream passing on the faster lane is joined, not waited out
//   behind the slow car),
// and not within hold_s of its last request.
#include <limits>

#include "cosim/route_geometry.hpp"
#include "cosim/traffic_sim.hpp"

namespace eco::cosim {

struct LaneChoiceOptions {
  bool enabled = true;              // --lane-choice
  double range_m = 100.0;           // leaders beyond it do not count
  double held_mps = 2.0;            // the own leader is this much slower than the limit
  double gain_mps = 1.5;            // the neighbouring lane's expected speed beats the own lane's by this
  double min_speed_mps = 5.0;       // not from a queue
  double junction_clear_m = 80.0;   // no change this near a signal or stop line: the queues sort by lane there
  double hold_s = 10.0;             // between two requests (SUMO's change takes a few seconds)
  double request_s = 3.0;           // how long SUMO holds a request while it waits for a gap
};

// What the ego sees around it this step.
struct LaneScene {
  double t_s = 0.0;
  double speed_mps = 0.0;
  double limit_mps = 0.0;
  double junction_ahead_m = std::numeric_limits<double>::infinity();  // nearest signal or stop line ahead
  double red_ahead_m = std::numeric_limits<double>::infinity();       // the next signal's line, if not green
  LeaderInfo leader;                                                  // on the own lane
  NeighborLane left, right;
};

class LaneChoice {
 public:
  explicit LaneChoice(const LaneChoiceOptions& options) : o_(options) {}
  // Whether the own lane's leader holds the ego (every condition above but the neighbouring lanes').
  bool held(const LaneScene& scene) const;
  // +1 (left), -1 (right) or 0 (stay); a non-zero answer is a request made at scene.t_s.
  int decide(const LaneScene& scene);
  const LaneChoiceOptions& options() const { return o_; }

 private:
  double expectedSpeed_mps(const LeaderInfo& leader, const LaneScene& scene) const;
  LaneChoiceOptions o_;
  double last_request_s_ = -std::numeric_limits<double>::infinity();
};

// Reads the scene from the sim (the nearest junction from the route geometry), decides, and hands a request to the sim. Returns the direction asked for (0: none).
int chooseLane(TrafficSim& sim, const RouteGeometry& geom, double distance_m, const EgoState& ego,
               const LeaderInfo& leader, LaneChoice* choice);

}  // namespace eco::cosim
