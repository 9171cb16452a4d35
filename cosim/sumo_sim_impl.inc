// The body of LibsumoSim and TraciSim, written once over an API traits type.
//
// Included ONLY by libsumo_sim.cpp and traci_sim.cpp, after each has included SUMO's headers with its own
// defines: libsumo.h puts the API classes into namespace libsumo, libtraci.h (LIBTRACI defined) into
// namespace libtraci. The two APIs have the same static functions, so the code below is instantiated once
// per API: SumoSimBase<LibsumoApi> and SumoSimBase<TraciApi> are different classes and nothing from the two
// header sets meets in one translation unit. The data types (libsumo::TraCILogic, libsumo::TraCIException,
// ...) are in namespace libsumo for both and identical, so that sharing is harmless.
//
// What SUMO reports every step comes by subscription (cosim/sumo_results.hpp) and what is read on demand is
// read once a step: the ego's next signals, its best lanes and its leader are kept until the next step.
//
// Requires: <libsumo/libsumo.h> or <libsumo/libtraci.h> included, "cosim/traffic_sim.hpp" and
// "cosim/runner/sumo_args.hpp".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cosim/sumo_results.hpp"

namespace eco::cosim::detail {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kSameStopLineTolerance_m = 2.0;

// SUMO's sentinel for "no value" in TraCIPhase::minDur/maxDur.
inline bool validDuration(double d) { return d > 0.0 && d < 1e9; }

template <class Api>
class SumoSimBase : public TrafficSim {
 public:
  explicit SumoSimBase(const char* name) : name_(name) {}
  ~SumoSimBase() override {
    try {
      close();
    } catch (...) {
    }
  }

  double time_s() const override { return time_s_; }
  double stepLength_s() const override { return step_length_s_; }

  int expectedVehicles() override {
    return guard("simulation.getMinExpectedNumber", "", [&] { return Api::Simulation::getMinExpectedNumber(); });
  }

  void step() override {
    requireRunning("step");
    events_ = StepEvents{};
    // Where the ego's next signal was before the step: if it is gone from getNextTLS after the step, the
    // ego crossed its stop line during the step, and SUMO's state of that link in that step decides.
    std::vector<libsumo::TraCINextTLSData> before;
    if (ego_in_network_) before = nextTls();
    guard("simulation.step", "", [&] {
      Api::Simulation::step();
      return 0;
    });
    next_tls_.reset();
    best_lanes_.reset();
    leader_.reset();
    const libsumo::TraCIResults sim = guard("simulation.getSubscriptionResults", "", [&] {
      const auto r = Api::Simulation::getSubscriptionResults();
      time_s_ = doubleOf(r, libsumo::VAR_TIME);
      return r;
    });
    readSignals();
    collectEvents(sim, before);
    readEgo();
    trackPhases();
  }

  void close() override {
    if (!running_) return;
    running_ = false;
    try {
      Api::Simulation::close();
    } catch (const std::exception&) {
      // SUMO may be gone already (that is often why we close); nothing left to release.
    }
  }

  void insertEgo(const EgoSpec& ego) override {
    requireRunning("insertEgo");
    ego_ = ego;
    std::string route_id = ego.route_id;
    if (!ego.edges.empty()) {
      route_id = "ecodrive_" + ego.id + "_route";  // not "ego_route": corridors define that one already
      guard("route.add", route_id, [&] {
        Api::Route::add(route_id, ego.edges);
        return 0;
      });
    }
    if (route_id.empty()) throw SimError(msg("insertEgo", ego.id, "needs a route id or a list of edges"));
    char speed[32], pos[32];
    std::snprintf(speed, sizeof speed, "%.3f", ego.depart_speed_mps);
    std::snprintf(pos, sizeof pos, "%.3f", ego.depart_pos_m);
    guard("vehicle.add", ego.id, [&] {
      Api::Vehicle::add(ego.id, route_id, ego.type_id, "now", ego.depart_lane, pos, speed);
      return 0;
    });
    ego_inserted_ = true;
    ego_arrived_ = false;
    ego_in_network_ = false;
    ego_now_.clear();
    min_gap_m_ = -1.0;
    length_m_ = -1.0;
  }

  bool egoInNetwork() override { return ego_in_network_; }
  bool egoArrived() const override { return ego_arrived_; }

  std::vector<std::string> egoRouteEdges() override {
    requireEgo("egoRouteEdges");
    return guard("vehicle.getRoute", ego_.id, [&] { return Api::Vehicle::getRoute(ego_.id); });
  }

  void setEgoSpeed(double speed_mps) override {
    requireEgo("setEgoSpeed");
    guard("vehicle.setSpeed", ego_.id, [&] {
      Api::Vehicle::setSpeed(ego_.id, speed_mps < 0.0 ? -1.0 : speed_mps);
      return 0;
    });
  }

  void setEgoSpeedMode(int mode) override {
    requireEgo("setEgoSpeedMode");
    guard("vehicle.setSpeedMode", ego_.id, [&] {
      Api::Vehicle::setSpeedMode(ego_.id, mode);
      return 0;
    });
  }

  EgoState egoState() override {
    requireEgo("egoState");
    const std::string& id = ego_.id;
    EgoState s;
    if (!ego_now_.empty()) {
      guard("vehicle subscription", id, [&] {
        s.speed_mps = doubleOf(ego_now_, libsumo::VAR_SPEED);
        s.accel_mps2 = doubleOf(ego_now_, libsumo::VAR_ACCELERATION);
        s.grade = std::tan(doubleOf(ego_now_, libsumo::VAR_SLOPE) * kDegToRad);
        s.lane_id = stringOf(ego_now_, libsumo::VAR_LANE_ID);
        s.lane_pos_m = doubleOf(ego_now_, libsumo::VAR_LANEPOSITION);
        s.route_index = intOf(ego_now_, libsumo::VAR_ROUTE_INDEX);
        s.odometer_m = doubleOf(ego_now_, libsumo::VAR_DISTANCE);
        s.allowed_speed_mps = doubleOf(ego_now_, libsumo::VAR_ALLOWED_SPEED);
        s.speed_without_traci_mps = doubleOf(ego_now_, libsumo::VAR_SPEED_WITHOUT_TRACI);
        return 0;
      });
      s.distance_m = s.odometer_m;
      return s;
    }
    guard("vehicle state", id, [&] {
      s.speed_mps = Api::Vehicle::getSpeed(id);
      s.accel_mps2 = Api::Vehicle::getAcceleration(id);
      s.grade = std::tan(Api::Vehicle::getSlope(id) * kDegToRad);
      s.lane_id = Api::Vehicle::getLaneID(id);
      s.lane_pos_m = Api::Vehicle::getLanePosition(id);
      s.route_index = Api::Vehicle::getRouteIndex(id);
      s.odometer_m = Api::Vehicle::getDistance(id);
      s.allowed_speed_mps = Api::Vehicle::getAllowedSpeed(id);
      s.speed_without_traci_mps = Api::Vehicle::getSpeedWithoutTraCI(id);
      return 0;
    });
    // The route coordinate needs the route's geometry; the bridge (route_geometry.hpp) fills distance_m.
    s.distance_m = s.odometer_m;
    return s;
  }

  LeaderInfo leader(double range_m) override {
    requireEgo("leader");
    if (leader_ && leader_->first == range_m) return leader_->second;
    leader_.emplace(range_m, readLeader(range_m));
    return leader_->second;
  }

  LeaderInfo readLeader(double range_m) {
    LeaderInfo info;
    const auto lead = guard("vehicle.getLeader", ego_.id, [&] { return Api::Vehicle::getLeader(ego_.id, range_m); });
    if (lead.first.empty()) return info;  // SUMO returns ("", -1) when nobody is within range
    // SUMO's leader distance is measured from the ego's front plus its minGap; report bumper to bumper.
    info.gap_m = lead.second + egoMinGap_m();
    if (info.gap_m > range_m) return info;
    info.present = true;
    info.id = lead.first;
    info.speed_mps = guard("vehicle.getSpeed", lead.first, [&] { return Api::Vehicle::getSpeed(lead.first); });
    info.accel_mps2 =
        guard("vehicle.getAcceleration", lead.first, [&] { return Api::Vehicle::getAcceleration(lead.first); });
    return info;
  }

  NeighborLane neighborLane(int direction, double range_m) override {
    requireEgo("neighborLane");
    const std::string& id = ego_.id;
    NeighborLane n;
    const std::string edge =
        ego_now_.empty() ? guard("vehicle.getRoadID", id, [&] { return Api::Vehicle::getRoadID(id); })
                         : guard("vehicle subscription", id, [&] { return stringOf(ego_now_, libsumo::VAR_ROAD_ID); });
    if (edge.empty() || edge[0] == ':') return n;  // on a junction
    const int lane_index =
        ego_now_.empty() ? guard("vehicle.getLaneIndex", id, [&] { return Api::Vehicle::getLaneIndex(id); })
                         : guard("vehicle subscription", id, [&] { return intOf(ego_now_, libsumo::VAR_LANE_INDEX); });
    const std::string own = edge + "_" + std::to_string(lane_index);
    const std::string beside = edge + "_" + std::to_string(lane_index + direction);
    if (!best_lanes_) best_lanes_ = guard("vehicle.getBestLanes", id, [&] { return Api::Vehicle::getBestLanes(id); });
    double own_length = -1.0, beside_length = -1.0;
    for (const auto& b : *best_lanes_) {
      if (b.laneID == own) own_length = b.length;
      if (b.laneID == beside && b.allowsContinuation) beside_length = b.length;
    }
    n.usable = beside_length >= 0.0 && beside_length >= own_length;
    if (!n.usable) return n;
    const int mode = direction > 0 ? 0b010 : 0b011;  // leaders (bit 1) on the left (bit 0 clear) or right lane
    for (const auto& v : guard("vehicle.getNeighbors", id, [&] { return Api::Vehicle::getNeighbors(id, mode); })) {
      const double gap = v.second + egoMinGap_m();  // measured like getLeader's: from the front plus minGap
      if (v.first.empty() || gap > range_m || gap >= n.leader.gap_m) continue;
      n.leader.present = true;
      n.leader.id = v.first;
      n.leader.gap_m = gap;
      n.leader.speed_mps = guard("vehicle.getSpeed", v.first, [&] { return Api::Vehicle::getSpeed(v.first); });
    }
    return n;
  }

  void changeEgoLane(int direction, double duration_s) override {
    requireEgo("changeEgoLane");
    guard("vehicle.changeLaneRelative", ego_.id, [&] {
      Api::Vehicle::changeLaneRelative(ego_.id, direction, duration_s);
      return 0;
    });
  }

  std::vector<SignalAhead> signalsAhead(double range_m) override {
    requireEgo("signalsAhead");
    std::vector<SignalAhead> out;
    for (const auto& n : nextTls()) {
      if (n.dist > range_m) break;  // getNextTLS is ordered by distance
      SignalAhead a;
      a.tls_id = n.id;
      a.link_index = n.tlIndex;
      a.distance_m = n.dist;
      a.state = n.state;
      a.program = program(n.id);
      out.push_back(std::move(a));
    }
    return out;
  }

  double egoMinGap_m() override {
    if (min_gap_m_ < 0.0) {
      min_gap_m_ =
          guard("vehicletype.getMinGap", ego_.type_id, [&] { return Api::VehicleType::getMinGap(ego_.type_id); });
    }
    return min_gap_m_;
  }
  double egoLength_m() override {
    if (length_m_ < 0.0) {
      length_m_ =
          guard("vehicletype.getLength", ego_.type_id, [&] { return Api::VehicleType::getLength(ego_.type_id); });
    }
    return length_m_;
  }

  const StepEvents& lastEvents() const override { return events_; }

  SignalProgram signalProgram(const std::string& tls_id) override {
    requireRunning("signalProgram");
    return program(tls_id);
  }
  std::vector<std::string> signalIds() override {
    requireRunning("signalIds");
    return guard("trafficlight.getIDList", "", [&] { return Api::TrafficLight::getIDList(); });
  }

  bool hasEdge(const std::string& edge_id) override {
    requireRunning("hasEdge");
    if (edges_.empty()) {
      for (const auto& e : guard("edge.getIDList", "", [&] { return Api::Edge::getIDList(); })) edges_.insert(e);
    }
    return edges_.count(edge_id) > 0;
  }

  std::vector<LaneInfo> edgeLanes(const std::string& edge_id) override {
    const int n = guard("edge.getLaneNumber", edge_id, [&] { return Api::Edge::getLaneNumber(edge_id); });
    std::vector<LaneInfo> lanes;
    for (int i = 0; i < n; ++i) lanes.push_back(laneInfo(edge_id + "_" + std::to_string(i)));
    return lanes;
  }

  LaneInfo laneInfo(const std::string& lane_id) override {
    LaneInfo li;
    li.lane_id = lane_id;
    guard("lane info", lane_id, [&] {
      li.edge_id = Api::Lane::getEdgeID(lane_id);
      li.length_m = Api::Lane::getLength(lane_id);
      li.max_speed_mps = Api::Lane::getMaxSpeed(lane_id);
      return 0;
    });
    const auto us = lane_id.rfind('_');
    li.index = us == std::string::npos ? 0 : std::atoi(lane_id.c_str() + us + 1);
    li.internal = !lane_id.empty() && lane_id[0] == ':';
    return li;
  }

  std::vector<LaneLink> laneLinks(const std::string& lane_id) override {
    buildTlsLinkIndex();
    const auto links = guard("lane.getLinks", lane_id, [&] { return Api::Lane::getLinks(lane_id); });
    std::vector<LaneLink> out;
    for (const auto& c : links) {
      LaneLink l;
      l.to_lane = c.approachedLane;
      l.via_lane = c.approachedInternal;
      l.state = c.state.empty() ? 'M' : c.state[0];
      const auto it = tls_links_.find(lane_id + "|" + c.approachedLane);
      if (it != tls_links_.end()) {
        l.tls_id = it->second.first;
        l.tls_link_index = it->second.second;
      }
      out.push_back(l);
    }
    return out;
  }

  Point3 lanePoint(const std::string& lane_id, double pos_m) override {
    const LaneInfo li = laneInfo(lane_id);
    const auto p = guard("simulation.convert3D", lane_id, [&] {
      return Api::Simulation::convert3D(li.edge_id, std::clamp(pos_m, 0.0, li.length_m), li.index);
    });
    return Point3{p.x, p.y, p.z};
  }

  std::vector<std::string> findRoute(const std::string& from, const std::string& to,
                                     const std::string& type_id) override {
    requireRunning("findRoute");
    const auto stage = guard("simulation.findRoute", from + " -> " + to,
                             [&] { return Api::Simulation::findRoute(from, to, type_id); });
    return stage.edges;
  }

  std::vector<std::string> routeEdges(const std::string& route_id) override {
    requireRunning("routeEdges");
    return guard("route.getEdges", route_id, [&] { return Api::Route::getEdges(route_id); });
  }

 protected:
  // After start: read the step length and the time, begin watching every signal's phase, and subscribe to
  // what each step reports (the values now are read directly; the subscriptions bring them from the first
  // step on).
  void afterStart() {
    running_ = true;
    time_s_ = guard("simulation.getTime", "", [&] { return Api::Simulation::getTime(); });
    step_length_s_ = guard("simulation.getDeltaT", "", [&] { return Api::Simulation::getDeltaT(); });
    phase_watch_.clear();
    signals_now_.clear();
    for (const auto& id : guard("trafficlight.getIDList", "", [&] { return Api::TrafficLight::getIDList(); })) {
      SignalNow& now = signals_now_[id];
      guard("trafficlight state", id, [&] {
        now.phase = Api::TrafficLight::getPhase(id);
        now.program = Api::TrafficLight::getProgram(id);
        now.next_switch_s = Api::TrafficLight::getNextSwitch(id);
        Api::TrafficLight::subscribe(id, signalVariables());
        return 0;
      });
      PhaseWatch w;
      w.phase = now.phase;
      w.program = now.program;
      phase_watch_[id] = w;
    }
    guard("simulation.subscribe", "", [&] {
      Api::Simulation::subscribe(simulationVariables());
      return 0;
    });
  }

  // Run f, turning SUMO's exceptions into ours with the call, the object and the sim time in the message.
  template <class F>
  auto guard(const char* what, const std::string& object, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const libsumo::FatalTraCIError& e) {
      running_ = false;
      throw SimFatalError(msg(what, object, e.what()));
    } catch (const libsumo::TraCIException& e) {
      throw SimError(msg(what, object, e.what()));
    } catch (const SimError&) {
      throw;
    } catch (const SimFatalError&) {
      throw;
    } catch (const std::exception& e) {
      // libtraci's socket errors (tcpip::SocketException) and SUMO's ProcessError land here: SUMO is gone.
      running_ = false;
      throw SimFatalError(msg(what, object, e.what() + socket_note_));
    }
  }

  std::string msg(const char* what, const std::string& object, const std::string& detail) const {
    std::ostringstream os;
    os << name_ << " at t=" << time_s_ << " s: " << what;
    if (!object.empty()) os << " '" << object << "'";
    os << ": " << detail;
    return os.str();
  }

  void requireRunning(const char* what) const {
    if (!running_) throw SimFatalError(msg(what, "", "the simulation is not running (not started, closed, or failed)"));
  }
  void requireEgo(const char* what) const {
    requireRunning(what);
    if (!ego_in_network_) throw SimError(msg(what, ego_.id, "the ego is not in the network"));
  }

  std::string name_;
  std::string socket_note_;  // appended to socket errors (TraciSim: what a read time-out means)
  bool running_ = false;
  double time_s_ = 0.0;
  double step_length_s_ = 0.0;

 private:
  struct PhaseWatch {
    int phase = 0;
    std::string program;
    double start_s = 0.0;
    bool known = false;  // false until the first phase change we see
  };
  struct SignalNow {
    int phase = 0;
    std::string program;
    double next_switch_s = 0.0;  // SUMO's sim time of the next switch
  };
  struct LogicCache {
    std::string program_id;
    SignalProgramType type = SignalProgramType::kFixedTime;
    std::vector<SignalPhase> phases;
    std::vector<double> detector_lead_s;
    double max_gap_s = 3.0;
  };

  // An actuated program's own detectors (SUMO names the loops it builds for a program "TLS_PROGRAM_D..."): per
  // controlled link, the time from the loop on its incoming lane to the stop line at the lane's limit; and
  // the program's max-gap (SUMO's default 3 s where the program sets none).
  void actuatedDetectors(const std::string& tls_id, LogicCache* cache) {
    const std::string prefix = tls_id + "_" + cache->program_id + "_D";
    std::map<std::string, double> loop_pos_m;  // incoming lane -> the program's loop nearest the line
    for (const auto& id : guard("inductionloop.getIDList", "", [&] { return Api::InductionLoop::getIDList(); })) {
      if (id.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string lane = guard("inductionloop.getLaneID", id, [&] { return Api::InductionLoop::getLaneID(id); });
      const double pos = guard("inductionloop.getPosition", id, [&] { return Api::InductionLoop::getPosition(id); });
      auto it = loop_pos_m.find(lane);
      if (it == loop_pos_m.end() || pos > it->second) loop_pos_m[lane] = pos;
    }
    const auto links =
        guard("trafficlight.getControlledLinks", tls_id, [&] { return Api::TrafficLight::getControlledLinks(tls_id); });
    cache->detector_lead_s.assign(links.size(), 0.0);
    for (size_t i = 0; i < links.size(); ++i) {
      if (links[i].empty()) continue;
      const auto it = loop_pos_m.find(links[i].front().fromLane);
      if (it == loop_pos_m.end()) continue;
      const LaneInfo li = laneInfo(it->first);
      if (li.max_speed_mps <= 0.0) continue;
      cache->detector_lead_s[i] = std::max(0.0, li.length_m - it->second) / li.max_speed_mps;
    }
    const std::string gap = guard("trafficlight.getParameter", tls_id,
                                  [&] { return Api::TrafficLight::getParameter(tls_id, "max-gap"); });
    char* end = nullptr;
    const double g = std::strtod(gap.c_str(), &end);
    if (!gap.empty() && end && *end == '\0' && g >= 0.0) cache->max_gap_s = g;
  }

  // The step's signal states from the subscriptions; a signal without results keeps its last values.
  void readSignals() {
    const auto all = guard("trafficlight.getAllSubscriptionResults", "",
                           [&] { return Api::TrafficLight::getAllSubscriptionResults(); });
    for (const auto& entry : all) {
      SignalNow& now = signals_now_[entry.first];
      guard("trafficlight subscription", entry.first, [&] {
        now.phase = intOf(entry.second, libsumo::TL_CURRENT_PHASE);
        now.program = stringOf(entry.second, libsumo::TL_CURRENT_PROGRAM);
        now.next_switch_s = doubleOf(entry.second, libsumo::TL_NEXT_SWITCH);
        return 0;
      });
    }
  }

  // The ego's state of this step from its subscription, made when it departed: empty in the step it
  // departed (egoState then reads each value) and once it has left.
  void readEgo() {
    ego_now_.clear();
    if (!ego_in_network_) return;
    if (events_.ego_departed) {
      guard("vehicle.subscribe", ego_.id, [&] {
        Api::Vehicle::subscribe(ego_.id, egoVariables());
        return 0;
      });
      return;
    }
    ego_now_ = guard("vehicle.getSubscriptionResults", ego_.id,
                     [&] { return Api::Vehicle::getSubscriptionResults(ego_.id); });
  }

  // The ego's next signals, read once a step.
  const std::vector<libsumo::TraCINextTLSData>& nextTls() {
    if (!next_tls_) next_tls_ = guard("vehicle.getNextTLS", ego_.id, [&] { return Api::Vehicle::getNextTLS(ego_.id); });
    return *next_tls_;
  }

  void collectEvents(const libsumo::TraCIResults& sim, const std::vector<libsumo::TraCINextTLSData>& before) {
    const auto in_step = [&](int var) {
      return guard("simulation subscription", "", [&] { return stringsOf(sim, var); });
    };
    if (guard("simulation subscription", "", [&] { return intOf(sim, libsumo::VAR_COLLIDING_VEHICLES_NUMBER); }) > 0) {
      for (const auto& c : guard("simulation.getCollisions", "", [&] { return Api::Simulation::getCollisions(); })) {
        events_.collisions.push_back(CollisionEvent{c.collider, c.victim, c.type, c.lane, time_s_});
      }
    }
    events_.teleported_ids = in_step(libsumo::VAR_TELEPORT_STARTING_VEHICLES_IDS);
    if (!ego_inserted_) return;
    for (const auto& id : in_step(libsumo::VAR_DEPARTED_VEHICLES_IDS)) {
      if (id == ego_.id) {
        ego_in_network_ = true;
        events_.ego_departed = true;
      }
    }
    for (const auto& id : in_step(libsumo::VAR_ARRIVED_VEHICLES_IDS)) {
      if (id == ego_.id) {
        ego_in_network_ = false;
        ego_arrived_ = true;
        events_.ego_arrived = true;
      }
    }
    if (before.empty()) return;
    // Crossed the nearest stop line during this step? Then it is no longer first in getNextTLS (or the
    // ego arrived right behind it). SUMO's state of the link now is the state during this step's move
    // (signals switch at the start of a step, before vehicles move).
    const std::vector<libsumo::TraCINextTLSData> after =
        ego_in_network_ ? nextTls() : std::vector<libsumo::TraCINextTLSData>{};
    for (const auto& b : before) {
      // Same signal, not farther than before: still ahead. The link index is not compared, as a lane change
      // moves the ego onto another link of the same stop line; the distance tolerance covers the small
      // difference between parallel lanes, while a second stop line of the same signal further on (a
      // joined signal controlling two junctions) is much farther.
      const bool still_ahead = std::any_of(after.begin(), after.end(), [&](const libsumo::TraCINextTLSData& a) {
        return a.id == b.id && a.dist <= b.dist + kSameStopLineTolerance_m;
      });
      if (still_ahead) break;  // signals further on were not passed either
      const std::string state = guard("trafficlight.getRedYellowGreenState", b.id,
                                      [&] { return Api::TrafficLight::getRedYellowGreenState(b.id); });
      const char s = b.tlIndex >= 0 && b.tlIndex < static_cast<int>(state.size()) ? state[b.tlIndex] : b.state;
      if (!isRedState(s) && !isYellowState(s)) continue;
      double v = 0.0;
      if (ego_in_network_) v = guard("vehicle.getSpeed", ego_.id, [&] { return Api::Vehicle::getSpeed(ego_.id); });
      auto& events = isRedState(s) ? events_.ego_red_light : events_.ego_yellow;
      events.push_back(RedLightEvent{b.id, b.tlIndex, s, time_s_, v});
    }
  }

  void trackPhases() {
    for (auto& entry : phase_watch_) {
      const std::string& id = entry.first;  // not a structured binding: C++17 lambdas cannot capture one (clang)
      auto& w = entry.second;
      const int phase = signals_now_.at(id).phase;
      if (phase != w.phase) {
        // The phase began at the start of this step (SUMO switches before it moves vehicles).
        w.phase = phase;
        w.start_s = time_s_ - step_length_s_;
        w.known = true;
      }
    }
  }

  // The live program of a signal: phases from the (cached) program logic, position from SUMO now.
  SignalProgram program(const std::string& tls_id) {
    SignalProgram p;
    p.tls_id = tls_id;
    const SignalNow now = signalNow(tls_id);
    p.program_id = now.program;
    auto& cache = logics_[tls_id];
    if (cache.program_id != p.program_id || cache.phases.empty()) {
      const auto logics = guard("trafficlight.getAllProgramLogics", tls_id,
                                [&] { return Api::TrafficLight::getAllProgramLogics(tls_id); });
      const auto it = std::find_if(logics.begin(), logics.end(),
                                   [&](const libsumo::TraCILogic& l) { return l.programID == p.program_id; });
      if (it == logics.end())
        throw SimError(msg("trafficlight program", tls_id, "program '" + p.program_id + "' not found"));
      cache.program_id = p.program_id;
      cache.type = it->type == libsumo::TRAFFICLIGHT_TYPE_STATIC     ? SignalProgramType::kFixedTime
                   : it->type == libsumo::TRAFFICLIGHT_TYPE_ACTUATED ? SignalProgramType::kActuated
                                                                     : SignalProgramType::kOther;
      cache.phases.clear();
      for (const auto& ph : it->phases) {
        SignalPhase sp;
        sp.state = ph->state;
        sp.duration_s = ph->duration;
        sp.min_duration_s = validDuration(ph->minDur) ? ph->minDur : ph->duration;
        sp.max_duration_s = validDuration(ph->maxDur) ? ph->maxDur : ph->duration;
        if (cache.type == SignalProgramType::kFixedTime) sp.min_duration_s = sp.max_duration_s = sp.duration_s;
        cache.phases.push_back(sp);
      }
      cache.detector_lead_s.clear();
      cache.max_gap_s = LogicCache{}.max_gap_s;
      if (cache.type == SignalProgramType::kActuated) actuatedDetectors(tls_id, &cache);
    }
    p.type = cache.type;
    p.phases = cache.phases;
    p.detector_lead_s = cache.detector_lead_s;
    p.max_gap_s = cache.max_gap_s;
    p.current_phase = now.phase;
    p.time_to_next_switch_s = now.next_switch_s - time_s_;
    const auto w = phase_watch_.find(tls_id);
    if (w != phase_watch_.end() && w->second.known && w->second.phase == p.current_phase) {
      p.elapsed_in_phase_s = time_s_ - w->second.start_s;
      p.elapsed_known = true;
    }
    return p;
  }

  // A signal's phase, program and next switch now: subscribed for the signals known at the start, read
  // directly for any other.
  SignalNow signalNow(const std::string& tls_id) {
    const auto it = signals_now_.find(tls_id);
    if (it != signals_now_.end()) return it->second;
    SignalNow now;
    guard("trafficlight state", tls_id, [&] {
      now.phase = Api::TrafficLight::getPhase(tls_id);
      now.program = Api::TrafficLight::getProgram(tls_id);
      now.next_switch_s = Api::TrafficLight::getNextSwitch(tls_id);
      return 0;
    });
    return now;
  }

  // Which signal link controls each (incoming lane, outgoing lane) pair, built once from every signal's
  // controlled links, so laneLinks() can say which links a signal controls.
  void buildTlsLinkIndex() {
    if (tls_index_built_) return;
    tls_index_built_ = true;
    for (const auto& id : guard("trafficlight.getIDList", "", [&] { return Api::TrafficLight::getIDList(); })) {
      const auto links =
          guard("trafficlight.getControlledLinks", id, [&] { return Api::TrafficLight::getControlledLinks(id); });
      for (int i = 0; i < static_cast<int>(links.size()); ++i) {
        for (const auto& l : links[i]) tls_links_.emplace(l.fromLane + "|" + l.toLane, std::make_pair(id, i));
      }
    }
  }

  EgoSpec ego_;
  bool ego_inserted_ = false;
  bool ego_in_network_ = false;
  bool ego_arrived_ = false;
  double min_gap_m_ = -1.0;
  double length_m_ = -1.0;
  StepEvents events_;
  std::map<std::string, PhaseWatch> phase_watch_;
  std::map<std::string, SignalNow> signals_now_;
  libsumo::TraCIResults ego_now_;  // the ego's subscribed state after the last step; empty: read each value
  // Read at most once between two steps: the ego's next signals, its best lanes, its leader (by range).
  std::optional<std::vector<libsumo::TraCINextTLSData>> next_tls_;
  std::optional<std::vector<libsumo::TraCIBestLanesData>> best_lanes_;
  std::optional<std::pair<double, LeaderInfo>> leader_;
  std::map<std::string, LogicCache> logics_;
  std::set<std::string> edges_;
  bool tls_index_built_ = false;
  std::map<std::string, std::pair<std::string, int>> tls_links_;
};

// The SUMO command line for a run: ours, each replaced by the extra argument of the same name (SUMO refuses
// an option given twice), then the extra arguments ours lack (cosim/runner/sumo_args.hpp).
inline std::vector<std::string> sumoArgs(const std::string& binary, const SimStartSpec& spec) {
  std::vector<std::string> ours{"-c",   spec.sumocfg_path, "--seed",      std::to_string(spec.seed),   "--no-step-log",
                                "true", "--collision.action", "warn", "--collision.check-junctions", "true"};
  if (spec.step_length_s > 0.0) {
    ours.push_back("--step-length");
    ours.push_back(std::to_string(spec.step_length_s));
  }
  std::vector<std::string> args{binary};
  for (auto& a : mergeSumoArgs(ours, spec.extra_args)) args.push_back(std::move(a));
  return args;
}

}  // namespace eco::cosim::detail
