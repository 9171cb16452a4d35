#pragma once
// ScriptedTrafficSim: a TrafficSim without SUMO, for unit tests of the bridge and of the controllers.
//
// The road is straight and flat or on a constant grade, one lane (or two: ScriptedRoad::passing_lane), cut into
// edges "e0", "e1", ... at each signal and stop sign (so the route geometry finds them through laneLinks(), as it
// does in SUMO). Signals run fixed-time programs from their offset; an optional leader drives at a constant
// speed. The ego moves like a SUMO vehicle with Euler integration: each step its speed becomes the commanded
// one (or its own driver's) within the type's acceleration and deceleration, then position += speed * step.
//
// Its own driver (when no speed is commanded) is a plain stand-in for SUMO's: drive at the limit, keep a
// stopping distance to the leader, stop at a red or a yellow it can stop for, stop at stop signs. With a
// commanded speed and kSpeedModeDefault those checks still cap the command, as in SUMO; kSpeedModeStrict
// drops them, and violations are reported.
#include <optional>
#include <string>
#include <vector>

#include "cosim/traffic_sim.hpp"

namespace eco::cosim {

struct ScriptedSignal {
  std::string id;                   // tls id
  double position_m = 0.0;          // stop line, from the road start
  std::vector<SignalPhase> phases;  // one-character states (one controlled link, index 0)
  double offset_s = 0.0;            // the program is offset_s into its cycle at t = 0
};

struct ScriptedLeader {
  std::string id = "leader";
  double start_pos_m = 50.0;  // front bumper at t = 0
  double speed_mps = 8.0;     // constant
  double length_m = 5.0;
};

struct ScriptedRoad {
  double length_m = 1000.0;
  double speed_limit_mps = 13.89;
  double grade = 0.0;  // rise/run, the whole road
  std::vector<ScriptedSignal> signals;
  std::vector<double> stop_signs_m;  // stop lines of stop signs
  std::optional<ScriptedLeader> leader;
  // A second lane left of the first, free of traffic (the leader keeps to lane 0); the ego changes into it
  // at once when asked, and back when it is clear of the leader by its minGap.
  bool passing_lane = false;
  double step_length_s = 0.1;
  // The ego's type.
  double ego_accel_mps2 = 2.6;
  double ego_decel_mps2 = 4.5;
  double ego_length_m = 4.8;
  double ego_min_gap_m = 2.5;
};

class ScriptedTrafficSim final : public TrafficSim {
 public:
  explicit ScriptedTrafficSim(ScriptedRoad road);

  void start(const SimStartSpec& spec) override;
  void step() override;
  double time_s() const override { return time_s_; }
  double stepLength_s() const override { return road_.step_length_s; }
  int expectedVehicles() override;
  void close() override { running_ = false; }

  void insertEgo(const EgoSpec& ego) override;
  bool egoInNetwork() override { return ego_in_; }
  bool egoArrived() const override { return ego_arrived_; }
  std::vector<std::string> egoRouteEdges() override { return edge_ids_; }
  void setEgoSpeed(double speed_mps) override { command_mps_ = speed_mps; }
  void setEgoSpeedMode(int mode) override { speed_mode_ = mode; }
  EgoState egoState() override;
  LeaderInfo leader(double range_m) override;
  NeighborLane neighborLane(int direction, double range_m) override;
  void changeEgoLane(int direction, double duration_s) override;
  std::vector<SignalAhead> signalsAhead(double range_m) override;
  double egoMinGap_m() override { return road_.ego_min_gap_m; }
  double egoLength_m() override { return road_.ego_length_m; }
  const StepEvents& lastEvents() const override { return events_; }
  SignalProgram signalProgram(const std::string& tls_id) override;
  std::vector<std::string> signalIds() override;

  bool hasEdge(const std::string& edge_id) override;
  std::vector<LaneInfo> edgeLanes(const std::string& edge_id) override;
  LaneInfo laneInfo(const std::string& lane_id) override;
  std::vector<LaneLink> laneLinks(const std::string& lane_id) override;
  Point3 lanePoint(const std::string& lane_id, double pos_m) override;
  std::vector<std::string> findRoute(const std::string& from, const std::string& to,
                                     const std::string& type_id) override;
  std::vector<std::string> routeEdges(const std::string& route_id) override;

  // The live program of a scripted signal at time t_s (exposed for tests).
  SignalProgram programAt(const ScriptedSignal& s, double t_s) const;
  // The ego's front position on the road (tests).
  double egoPosition_m() const { return ego_pos_m_; }
  int egoLane() const { return ego_lane_; }

 private:
  int edgeIndex(const std::string& edge_or_lane) const;
  double leaderPos_m() const;
  // The leader within range_m ahead of the ego's front, were the ego on lane 0.
  LeaderInfo leaderOnLane0(double range_m) const;
  // The own driver's speed for the next step and its parts (each a speed it can still stop from; 1e9: no cap).
  struct SpeedCaps {
    double v_own_mps = 0.0;   // limit, acceleration and every cap below
    double v_safe_mps = 1e9;  // SUMO's "safe speed" part (leader)
    double v_red_mps = 1e9;   // SUMO's "brake at red" part (signals; speed mode bit 4)
    double v_sign_mps = 1e9;  // right of way at stop signs (speed mode bit 3)
  };
  // Also counts the wait at a stop sign and releases it after kStopSignWait_s.
  SpeedCaps ownSpeedCaps(double dt_s, double t_next_s);
  // The speed driven: the command under the speed mode's checks, else the own driver's.
  double commandedSpeed(const SpeedCaps& caps, double dt_s) const;
  // Red and yellow crossings, a collision with the leader and the arrival, after the ego moved from old_pos_m.
  void bookEgoEvents(double old_pos_m, double t_next_s, double v_new_mps);

  ScriptedRoad road_;
  std::vector<std::string> edge_ids_;
  std::vector<double> edge_start_m_;  // one more than edges: the road end
  // What ends edge k: -1 nothing (the road end), else an index into signals (>= 0) or stop signs (encoded
  // as -2 - index).
  std::vector<int> edge_end_kind_;
  bool running_ = false;
  double time_s_ = 0.0;
  bool ego_pending_ = false, ego_in_ = false, ego_arrived_ = false;
  EgoSpec ego_;
  double ego_pos_m_ = 0.0, ego_v_mps_ = 0.0, ego_a_mps2_ = 0.0, ego_odometer_m_ = 0.0;
  double ego_v_own_mps_ = 0.0;
  double command_mps_ = -1.0;
  int speed_mode_ = kSpeedModeDefault;
  double stop_sign_wait_s_ = 0.0;  // time stopped at the current stop sign
  int stop_sign_done_ = -1;        // index of the last stop sign served
  int ego_lane_ = 0;               // 1: the passing lane
  StepEvents events_;
};

}  // namespace eco::cosim
