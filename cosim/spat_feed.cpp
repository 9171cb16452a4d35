// The feed's format (spat_feed.hpp, docs/SPAT_FEED.md): J2735 state names, one message as a line, and the
// checked reader.
#include "cosim/spat_feed.hpp"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "params/input_file.hpp"

namespace eco::cosim {
namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxFeedBytes = std::uintmax_t{1} << 30;  // 1 GiB: a long run at 10 messages a second
constexpr double kOrderTolerance_s = 1e-9;  // bounds that differ by rounding only are in order
constexpr int kMaxSignalGroup = 1 << 16;    // SUMO's link indices stay far below

struct NameOf {
  char state;
  const char* name;
};
// SUMO's link states (traffic_sim.hpp) and J2735's MovementPhaseState. Written: the first name of a state.
constexpr NameOf kNames[] = {
    {'G', "protected-Movement-Allowed"}, {'g', "permissive-Movement-Allowed"}, {'s', "stop-Then-Proceed"},
    {'o', "caution-Conflicting-Traffic"}, {'O', "dark"},                        {'y', "permissive-clearance"},
    {'Y', "protected-clearance"},         {'r', "stop-And-Remain"},             {'R', "stop-And-Remain"},
    {'u', "pre-Movement"},                {'G', "green"},                       {'y', "yellow"},
    {'r', "red"},                         {'r', "unavailable"},  // not known: not allowed to go
};

// One line's checks: each error names the file and line, the field, its value and what was expected.
class LineCheck {
 public:
  explicit LineCheck(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void bad(const std::string& field, const json& value, const std::string& expected) const {
    std::string shown = value.dump(-1, ' ', false, json::error_handler_t::replace);
    if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    throw std::invalid_argument(where_ + ": " + field + " = " + shown + ": expected " + expected);
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::invalid_argument(where_ + ": " + what); }
  const json& member(const json& obj, const char* key, const std::string& field, const std::string& expected) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(field + " is missing: expected " + expected);
    return *it;
  }
  const json& array(const json& obj, const char* key, const std::string& field, const std::string& expected) const {
    const json& v = member(obj, key, field, expected);
    if (!v.is_array() || v.empty()) bad(field, v, expected);
    return v;
  }
  double number(const json& obj, const char* key, const std::string& field, double lo, double hi,
                const std::string& expected) const {
    const json& v = member(obj, key, field, expected);
    if (!v.is_number()) bad(field, v, expected);
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) bad(field, v, expected);
    return x;
  }

 private:
  std::string where_;
};

constexpr double kMaxTime_s = 1e9;
const char* const kTimeExpected = "a time in seconds on the simulation clock, [-1e9, 1e9]";

PhaseEvent readEvent(const LineCheck& check, const json& ev, const std::string& field) {
  if (!ev.is_object()) check.bad(field, ev, "an object {eventState, timing}");
  PhaseEvent p;
  const json& name = check.member(ev, "eventState", field + ".eventState", "a J2735 MovementPhaseState name");
  try {
    if (!name.is_string()) throw std::invalid_argument("a J2735 MovementPhaseState name");
    p.state = stateOfName(name.get<std::string>());
  } catch (const std::invalid_argument& e) {
    check.bad(field + ".eventState", name, e.what());
  }
  const std::string tf = field + ".timing";
  const json& timing = check.member(ev, "timing", tf, "an object {minEndTime, maxEndTime, likelyTime, confidence}");
  if (!timing.is_object()) check.bad(tf, timing, "an object {minEndTime, maxEndTime, likelyTime, confidence}");
  if (timing.contains("startTime")) p.start_s = check.number(timing, "startTime", tf + ".startTime", -kMaxTime_s, kMaxTime_s, kTimeExpected);
  p.min_end_s = check.number(timing, "minEndTime", tf + ".minEndTime", -kMaxTime_s, kMaxTime_s, kTimeExpected);
  p.max_end_s = check.number(timing, "maxEndTime", tf + ".maxEndTime", -kMaxTime_s, kMaxTime_s, kTimeExpected);
  p.likely_end_s = check.number(timing, "likelyTime", tf + ".likelyTime", -kMaxTime_s, kMaxTime_s, kTimeExpected);
  p.confidence = check.number(timing, "confidence", tf + ".confidence", 0.0, 1.0, "a probability in [0, 1]");
  if (p.max_end_s < p.min_end_s - kOrderTolerance_s) {
    check.bad(tf + ".maxEndTime", timing["maxEndTime"], "at least minEndTime " + json(p.min_end_s).dump());
  }
  if (p.likely_end_s < p.min_end_s - kOrderTolerance_s || p.likely_end_s > p.max_end_s + kOrderTolerance_s) {
    check.bad(tf + ".likelyTime", timing["likelyTime"], "within [minEndTime, maxEndTime]");
  }
  if (!std::isnan(p.start_s) && p.start_s > p.min_end_s + kOrderTolerance_s) {
    check.bad(tf + ".startTime", timing["startTime"], "at most minEndTime " + json(p.min_end_s).dump());
  }
  return p;
}

// One signal group's events: each phase ends no earlier than the one before.
std::vector<PhaseEvent> readEvents(const LineCheck& check, const json& list, const std::string& field) {
  std::vector<PhaseEvent> out;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string ef = field + "[" + std::to_string(k) + "]";
    out.push_back(readEvent(check, list[k], ef));
    if (k == 0) continue;
    const PhaseEvent& a = out[k - 1];
    const PhaseEvent& b = out[k];
    if (b.min_end_s < a.min_end_s - kOrderTolerance_s) {
      check.bad(ef + ".timing.minEndTime", list[k]["timing"]["minEndTime"],
                "at least the previous event's minEndTime " + json(a.min_end_s).dump());
    }
    if (b.max_end_s < a.max_end_s - kOrderTolerance_s) {
      check.bad(ef + ".timing.maxEndTime", list[k]["timing"]["maxEndTime"],
                "at least the previous event's maxEndTime " + json(a.max_end_s).dump());
    }
  }
  return out;
}

SpatMessage readMessage(const LineCheck& check, const json& j) {
  if (!j.is_object()) check.bad("the line", j, "an object {time, intersection, states}");
  SpatMessage m;
  m.time_s = check.number(j, "time", "time", -kMaxTime_s, kMaxTime_s, kTimeExpected);
  const json& id = check.member(j, "intersection", "intersection", "the signal's id (a non-empty string)");
  if (!id.is_string() || id.get<std::string>().empty()) check.bad("intersection", id, "the signal's id (a non-empty string)");
  m.intersection = id.get<std::string>();
  const json& states = check.array(j, "states", "states", "a non-empty array of {signalGroup, state-time-speed}");
  for (size_t s = 0; s < states.size(); ++s) {
    const std::string sf = "states[" + std::to_string(s) + "]";
    const json& st = states[s];
    if (!st.is_object()) check.bad(sf, st, "an object {signalGroup, state-time-speed}");
    const std::string expected_group = "SUMO's link index, an integer in [0, " + std::to_string(kMaxSignalGroup) + "]";
    const json& g = check.member(st, "signalGroup", sf + ".signalGroup", expected_group);
    if (!g.is_number_integer() || g.get<long long>() < 0 || g.get<long long>() > kMaxSignalGroup) {
      check.bad(sf + ".signalGroup", g, expected_group);
    }
    const int group = static_cast<int>(g.get<long long>());
    for (const auto& [other, events] : m.groups) {
      if (other == group) check.bad(sf + ".signalGroup", g, "each signal group once in a message");
    }
    const std::string ef = sf + ".state-time-speed";
    const json& list = check.array(st, "state-time-speed", ef, "a non-empty array of movement events");
    m.groups.emplace_back(group, readEvents(check, list, ef));
  }
  return m;
}

nlohmann::ordered_json timingJson(const PhaseEvent& p) {
  nlohmann::ordered_json t;
  if (!std::isnan(p.start_s)) t["startTime"] = p.start_s;
  t["minEndTime"] = p.min_end_s;
  t["maxEndTime"] = p.max_end_s;
  t["likelyTime"] = p.likely_end_s;
  t["confidence"] = p.confidence;
  return t;
}

}  // namespace

std::string eventStateName(char sumo_state) {
  for (const NameOf& n : kNames) {
    if (n.state == sumo_state) return n.name;
  }
  throw std::invalid_argument(std::string("SPaT feed: link state '") + sumo_state +
                              "' has no J2735 name (expected one of SUMO's: G g s o O y Y r R u)");
}

char stateOfName(const std::string& name) {
  std::string known;
  std::set<std::string> listed;
  for (const NameOf& n : kNames) {
    if (name == n.name) return n.state;
    if (listed.insert(n.name).second) known += (known.empty() ? "" : ", ") + std::string(n.name);
  }
  throw std::invalid_argument("one of " + known);
}

std::string spatMessageLine(const SpatMessage& m) {
  nlohmann::ordered_json j;
  j["time"] = m.time_s;
  j["intersection"] = m.intersection;
  j["states"] = nlohmann::ordered_json::array();
  for (const auto& [group, phases] : m.groups) {
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const PhaseEvent& p : phases) events.push_back({{"eventState", eventStateName(p.state)}, {"timing", timingJson(p)}});
    j["states"].push_back({{"signalGroup", group}, {"state-time-speed", std::move(events)}});
  }
  return j.dump();
}

SpatFeed readSpatFeed(const std::string& path) {
  std::ifstream in = params::openInputFile(path, "a SPaT feed (JSON Lines, docs/SPAT_FEED.md)", kMaxFeedBytes);
  SpatFeed feed;
  std::map<std::pair<std::string, int>, long> line_of;  // the line of each track's latest message
  double t_prev = 0.0;
  long n_prev = 0;
  std::string text;
  for (long n = 1; std::getline(in, text); ++n) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;  // a blank line holds no message
    const LineCheck check(path + ":" + std::to_string(n));
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      check.fail(std::string("not one JSON object (") + e.what() + ")");
    }
    const SpatMessage m = readMessage(check, j);
    if (n_prev > 0 && m.time_s < t_prev) {
      check.bad("time", j["time"], "no earlier than line " + std::to_string(n_prev) + "'s " + json(t_prev).dump() +
                                       " (messages in time order)");
    }
    for (const auto& [group, phases] : m.groups) {
      const auto key = std::make_pair(m.intersection, group);
      SpatTrack& track = feed[key];
      if (!track.time_s.empty() && track.time_s.back() == m.time_s) {
        check.fail("intersection '" + m.intersection + "' signal group " + std::to_string(group) + " at time " +
                   json(m.time_s).dump() + " was given on line " + std::to_string(line_of[key]) +
                   " already: expected one message per intersection, signal group and time");
      }
      track.time_s.push_back(m.time_s);
      track.phases.push_back(phases);
      line_of[key] = n;
    }
    t_prev = m.time_s;
    n_prev = n;
  }
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return feed;
}

}  // namespace eco::cosim
