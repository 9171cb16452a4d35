#include "cosim/scripted_sim.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace eco::cosim {
namespace {

constexpr double kStopLineMargin_m = 0.5;  // where the own driver aims to stop before a stop line
constexpr double kStopSignWait_s = 1.0;    // how long it stands at a stop sign before going on

constexpr double kOwnBrakeShare = 0.8;  // the own driver plans stops at this share of the type's decel

std::string laneOf(const std::string& edge) { return edge + "_0"; }

// The highest speed for the next step from which the car can still stop within dist_m, with Euler steps
// (it first moves v * dt, then brakes at b): v dt + v^2 / (2 b) = dist (SUMO's Krauss uses the same idea).
double stopSpeed(double dist_m, double b_mps2, double dt_s) {
  if (dist_m <= 0.0) return 0.0;
  const double bt = b_mps2 * dt_s;
  return std::max(0.0, -bt + std::sqrt(bt * bt + 2.0 * b_mps2 * dist_m));
}

}  // namespace

ScriptedTrafficSim::ScriptedTrafficSim(ScriptedRoad road) : road_(std::move(road)) {
  // Cut the road at every signal and stop sign, in order of position.
  std::vector<std::pair<double, int>> cuts;
  for (int i = 0; i < static_cast<int>(road_.signals.size()); ++i) cuts.emplace_back(road_.signals[i].position_m, i);
  for (int i = 0; i < static_cast<int>(road_.stop_signs_m.size()); ++i)
    cuts.emplace_back(road_.stop_signs_m[i], -2 - i);
  std::sort(cuts.begin(), cuts.end());
  double s = 0.0;
  for (const auto& [pos, kind] : cuts) {
    if (pos <= s || pos >= road_.length_m) {
      std::ostringstream os;
      os << "ScriptedRoad: signal/stop sign at " << pos << " m must lie strictly inside the road (0, " << road_.length_m
         << ") m and not on another one";
      throw std::invalid_argument(os.str());
    }
    edge_ids_.push_back("e" + std::to_string(edge_ids_.size()));
    edge_start_m_.push_back(s);
    edge_end_kind_.push_back(kind);
    s = pos;
  }
  edge_ids_.push_back("e" + std::to_string(edge_ids_.size()));
  edge_start_m_.push_back(s);
  edge_end_kind_.push_back(-1);
  edge_start_m_.push_back(road_.length_m);
  for (const auto& sig : road_.signals) {
    for (const auto& ph : sig.phases) {
      if (ph.state.size() != 1 || ph.duration_s <= 0.0) {
        throw std::invalid_argument("ScriptedRoad: signal '" + sig.id +
                                    "': every phase needs a one-character state and a duration > 0 s");
      }
    }
    if (sig.phases.empty()) throw std::invalid_argument("ScriptedRoad: signal '" + sig.id + "' has no phases");
  }
}

void ScriptedTrafficSim::start(const SimStartSpec&) {
  running_ = true;
  time_s_ = 0.0;
}

int ScriptedTrafficSim::expectedVehicles() {
  int n = (ego_in_ || ego_pending_) ? 1 : 0;
  if (road_.leader && leaderPos_m() < road_.length_m) ++n;
  return n;
}

double ScriptedTrafficSim::leaderPos_m() const { return road_.leader->start_pos_m + road_.leader->speed_mps * time_s_; }

SignalProgram ScriptedTrafficSim::programAt(const ScriptedSignal& s, double t_s) const {
  SignalProgram p;
  p.tls_id = s.id;
  p.program_id = "0";
  p.type = SignalProgramType::kFixedTime;
  double cycle = 0.0;
  for (const auto& ph : s.phases) {
    SignalPhase q = ph;
    q.min_duration_s = q.max_duration_s = q.duration_s;
    p.phases.push_back(q);
    cycle += ph.duration_s;
  }
  double tc = std::fmod(t_s + s.offset_s, cycle);
  if (tc < 0.0) tc += cycle;
  int k = 0;
  while (k + 1 < static_cast<int>(s.phases.size()) && tc >= s.phases[k].duration_s) tc -= s.phases[k++].duration_s;
  p.current_phase = k;
  p.elapsed_in_phase_s = tc;
  p.elapsed_known = true;
  p.time_to_next_switch_s = s.phases[k].duration_s - tc;
  return p;
}

void ScriptedTrafficSim::insertEgo(const EgoSpec& ego) {
  if (!running_) throw SimFatalError("scripted: insertEgo before start");
  if (!ego.route_id.empty() && ego.edges.empty() && ego.route_id != "ego_route") {
    throw SimError("scripted: insertEgo: unknown route '" + ego.route_id + "' (only 'ego_route')");
  }
  ego_ = ego;
  ego_pending_ = true;
  ego_pos_m_ = ego.depart_pos_m;
  ego_v_mps_ = ego.depart_speed_mps;
  ego_lane_ = 0;
}

void ScriptedTrafficSim::step() {
  if (!running_) throw SimFatalError("scripted: step before start or after close");
  events_ = StepEvents{};
  const double dt = road_.step_length_s;
  const double t_next = time_s_ + dt;
  if (ego_pending_) {
    // Enters this step at its depart position and speed, as SUMO inserts at the start of a step.
    ego_pending_ = false;
    ego_in_ = true;
    events_.ego_departed = true;
    ego_odometer_m_ = 0.0;
    ego_a_mps2_ = 0.0;
    time_s_ = t_next;
    return;
  }
  if (ego_in_) {
    const double v = ego_v_mps_;
    const SpeedCaps caps = ownSpeedCaps(dt, t_next);
    const double v_new = commandedSpeed(caps, dt);
    ego_v_own_mps_ = caps.v_own_mps;
    const double old_pos = ego_pos_m_;
    ego_pos_m_ += v_new * dt;
    ego_odometer_m_ += v_new * dt;
    ego_a_mps2_ = (v_new - v) / dt;
    ego_v_mps_ = v_new;
    bookEgoEvents(old_pos, t_next, v_new);
  }
  time_s_ = t_next;
}

ScriptedTrafficSim::SpeedCaps ScriptedTrafficSim::ownSpeedCaps(double dt, double t_next) {
  const double v = ego_v_mps_;
  const double b = road_.ego_decel_mps2;
  SpeedCaps caps;
  caps.v_own_mps = std::min(road_.speed_limit_mps, v + road_.ego_accel_mps2 * dt);
  if (road_.leader && ego_lane_ == 0) {
    const double gap = leaderPos_m() - road_.leader->length_m - ego_pos_m_ - road_.ego_min_gap_m;
    const double vl = road_.leader->speed_mps;
    if (leaderPos_m() - road_.leader->length_m > ego_pos_m_ - 1.0)
      caps.v_safe_mps = stopSpeed(gap + vl * vl / (2.0 * b), b, dt);
  }
  for (int k = 0; k + 1 < static_cast<int>(edge_ids_.size()); ++k) {
    const double line = edge_start_m_[k + 1];
    const double dist = line - ego_pos_m_;
    if (dist < 0.0 || dist > 300.0) continue;
    const int kind = edge_end_kind_[k];
    bool must_stop = false;
    if (kind >= 0) {
      const SignalProgram p = programAt(road_.signals[kind], t_next);
      const char st = p.phases[p.current_phase].state[0];
      const bool can_stop = v * v / (2.0 * b) <= dist;
      must_stop = isRedState(st) || (isYellowState(st) && can_stop);
    } else if (kind <= -2) {
      must_stop = stop_sign_done_ != -2 - kind;
      if (must_stop && dist < 1.0 && v < 0.1) {
        stop_sign_wait_s_ += dt;
        if (stop_sign_wait_s_ >= kStopSignWait_s) {
          stop_sign_done_ = -2 - kind;
          stop_sign_wait_s_ = 0.0;
          must_stop = false;
        }
      }
    }
    if (must_stop) {
      double& cap = kind >= 0 ? caps.v_red_mps : caps.v_sign_mps;
      cap = std::min(cap, stopSpeed(dist - kStopLineMargin_m, kOwnBrakeShare * b, dt));
    }
    break;  // only the next line matters
  }
  caps.v_own_mps = std::min({caps.v_own_mps, caps.v_safe_mps, caps.v_red_mps, caps.v_sign_mps});
  return caps;
}

double ScriptedTrafficSim::commandedSpeed(const SpeedCaps& caps, double dt) const {
  const double v = ego_v_mps_;
  double v_new = caps.v_own_mps;
  if (command_mps_ >= 0.0) {
    v_new = command_mps_;
    if (speed_mode_ & 1) v_new = std::min(v_new, caps.v_safe_mps);
    if (speed_mode_ & 16) v_new = std::min(v_new, caps.v_red_mps);
    if (speed_mode_ & 8) v_new = std::min(v_new, caps.v_sign_mps);
    if (speed_mode_ & 2) v_new = std::min(v_new, v + road_.ego_accel_mps2 * dt);
  }
  if (command_mps_ < 0.0 || (speed_mode_ & 4)) v_new = std::max(v_new, v - road_.ego_decel_mps2 * dt);
  return std::max(0.0, v_new);
}

void ScriptedTrafficSim::bookEgoEvents(double old_pos_m, double t_next, double v_new_mps) {
  const double dt = road_.step_length_s;
  // Red-light violations: crossed a signal's stop line while it shows red in this step.
  for (int k = 0; k + 1 < static_cast<int>(edge_ids_.size()); ++k) {
    const double line = edge_start_m_[k + 1];
    if (edge_end_kind_[k] < 0 || !(old_pos_m < line && ego_pos_m_ >= line)) continue;
    const auto& sig = road_.signals[edge_end_kind_[k]];
    const SignalProgram p = programAt(sig, t_next);
    const char st = p.phases[p.current_phase].state[0];
    if (isRedState(st)) events_.ego_red_light.push_back(RedLightEvent{sig.id, 0, st, t_next, v_new_mps});
    if (isYellowState(st)) events_.ego_yellow.push_back(RedLightEvent{sig.id, 0, st, t_next, v_new_mps});
  }
  if (road_.leader && ego_lane_ == 0) {
    const double lead_back = road_.leader->start_pos_m + road_.leader->speed_mps * t_next - road_.leader->length_m;
    const double lead_back_before = lead_back - road_.leader->speed_mps * dt;
    if (lead_back < road_.length_m && ego_pos_m_ > lead_back && old_pos_m <= lead_back_before) {
      events_.collisions.push_back(
          CollisionEvent{ego_.id, road_.leader->id, "collision", laneOf(edge_ids_[0]), t_next});
    }
  }
  if (ego_pos_m_ >= road_.length_m) {
    ego_in_ = false;
    ego_arrived_ = true;
    events_.ego_arrived = true;
  }
}

EgoState ScriptedTrafficSim::egoState() {
  if (!ego_in_)
    throw SimError("scripted at t=" + std::to_string(time_s_) + " s: egoState: the ego is not in the network");
  EgoState s;
  int k = 0;
  while (k + 1 < static_cast<int>(edge_ids_.size()) && ego_pos_m_ >= edge_start_m_[k + 1]) ++k;
  s.distance_m = ego_pos_m_;
  s.odometer_m = ego_odometer_m_;
  s.speed_mps = ego_v_mps_;
  s.accel_mps2 = ego_a_mps2_;
  s.grade = road_.grade;
  s.lane_id = laneOf(edge_ids_[k]);
  s.lane_pos_m = ego_pos_m_ - edge_start_m_[k];
  s.route_index = k;
  s.allowed_speed_mps = road_.speed_limit_mps;
  s.speed_without_traci_mps = ego_v_own_mps_;
  return s;
}

LeaderInfo ScriptedTrafficSim::leader(double range_m) { return ego_lane_ == 0 ? leaderOnLane0(range_m) : LeaderInfo{}; }

NeighborLane ScriptedTrafficSim::neighborLane(int direction, double range_m) {
  NeighborLane n;
  const int target = ego_lane_ + direction;
  n.usable = ego_in_ && road_.passing_lane && (target == 0 || target == 1);
  if (n.usable && target == 0) n.leader = leaderOnLane0(range_m);
  return n;
}

void ScriptedTrafficSim::changeEgoLane(int direction, double) {
  const int target = ego_lane_ + direction;
  if (!ego_in_ || !road_.passing_lane || (target != 0 && target != 1)) return;
  if (target == 0 && road_.leader) {
    const double lead_front = leaderPos_m(), lead_back = lead_front - road_.leader->length_m;
    const double ego_back = ego_pos_m_ - road_.ego_length_m;
    const bool clear = ego_pos_m_ + road_.ego_min_gap_m <= lead_back || ego_back >= lead_front + road_.ego_min_gap_m;
    if (!clear) return;  // SUMO's change would wait for the gap
  }
  ego_lane_ = target;
}

LeaderInfo ScriptedTrafficSim::leaderOnLane0(double range_m) const {
  LeaderInfo info;
  if (!road_.leader || !ego_in_) return info;
  const double front = leaderPos_m();
  if (front >= road_.length_m) return info;
  const double gap = front - road_.leader->length_m - ego_pos_m_;
  if (gap < -road_.leader->length_m || gap > range_m) return info;
  info.present = true;
  info.id = road_.leader->id;
  info.gap_m = gap;
  info.speed_mps = road_.leader->speed_mps;
  return info;
}

std::vector<SignalAhead> ScriptedTrafficSim::signalsAhead(double range_m) {
  std::vector<SignalAhead> out;
  if (!ego_in_) return out;
  std::vector<const ScriptedSignal*> sorted;
  for (const auto& s : road_.signals) sorted.push_back(&s);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->position_m < b->position_m; });
  for (const auto* s : sorted) {
    const double d = s->position_m - ego_pos_m_;
    if (d < 0.0 || d > range_m) continue;
    SignalAhead a;
    a.tls_id = s->id;
    a.link_index = 0;
    a.distance_m = d;
    a.program = programAt(*s, time_s_);
    a.state = a.program.phases[a.program.current_phase].state[0];
    out.push_back(a);
  }
  return out;
}

SignalProgram ScriptedTrafficSim::signalProgram(const std::string& tls_id) {
  for (const auto& s : road_.signals) {
    if (s.id == tls_id) return programAt(s, time_s_);
  }
  throw SimError("scripted: signalProgram: no signal '" + tls_id + "'");
}

std::vector<std::string> ScriptedTrafficSim::signalIds() {
  std::vector<std::string> ids;
  for (const auto& s : road_.signals) ids.push_back(s.id);
  return ids;
}

int ScriptedTrafficSim::edgeIndex(const std::string& id) const {
  for (int k = 0; k < static_cast<int>(edge_ids_.size()); ++k) {
    if (id == edge_ids_[k] || id == laneOf(edge_ids_[k])) return k;
  }
  return -1;
}

bool ScriptedTrafficSim::hasEdge(const std::string& edge_id) {
  return edgeIndex(edge_id) >= 0 && edge_id.find('_') == std::string::npos;
}

std::vector<LaneInfo> ScriptedTrafficSim::edgeLanes(const std::string& edge_id) {
  if (!hasEdge(edge_id)) throw SimError("scripted: edgeLanes: no edge '" + edge_id + "'");
  return {laneInfo(laneOf(edge_id))};
}

LaneInfo ScriptedTrafficSim::laneInfo(const std::string& lane_id) {
  const int k = edgeIndex(lane_id);
  if (k < 0 || lane_id.find('_') == std::string::npos) throw SimError("scripted: laneInfo: no lane '" + lane_id + "'");
  LaneInfo li;
  li.lane_id = lane_id;
  li.edge_id = edge_ids_[k];
  li.length_m = edge_start_m_[k + 1] - edge_start_m_[k];
  li.max_speed_mps = road_.speed_limit_mps;
  return li;
}

std::vector<LaneLink> ScriptedTrafficSim::laneLinks(const std::string& lane_id) {
  const int k = edgeIndex(lane_id);
  if (k < 0) throw SimError("scripted: laneLinks: no lane '" + lane_id + "'");
  if (k + 1 >= static_cast<int>(edge_ids_.size())) return {};
  LaneLink l;
  l.to_lane = laneOf(edge_ids_[k + 1]);
  const int kind = edge_end_kind_[k];
  if (kind >= 0) {
    l.state = 'O';
    l.tls_id = road_.signals[kind].id;
    l.tls_link_index = 0;
  } else if (kind <= -2) {
    l.state = 's';
  } else {
    l.state = 'M';
  }
  return {l};
}

Point3 ScriptedTrafficSim::lanePoint(const std::string& lane_id, double pos_m) {
  const LaneInfo li = laneInfo(lane_id);
  const double s = edge_start_m_[edgeIndex(lane_id)] + std::clamp(pos_m, 0.0, li.length_m);
  return Point3{s, 0.0, road_.grade * s};
}

std::vector<std::string> ScriptedTrafficSim::findRoute(const std::string& from, const std::string& to,
                                                       const std::string&) {
  const int a = edgeIndex(from), b = edgeIndex(to);
  if (a < 0 || b < 0 || b < a) return {};
  return std::vector<std::string>(edge_ids_.begin() + a, edge_ids_.begin() + b + 1);
}

std::vector<std::string> ScriptedTrafficSim::routeEdges(const std::string& route_id) {
  if (route_id != "ego_route") throw SimError("scripted: routeEdges: no route '" + route_id + "' (only 'ego_route')");
  return edge_ids_;
}

}  // namespace eco::cosim
