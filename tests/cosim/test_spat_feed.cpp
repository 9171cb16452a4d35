// The recorded SPaT feed (cosim/spat_feed.*): a message written and read back gives the live forecast's
// windows for any speed of the car (the yellow rule applied on reading), the reader names the file, line,
// field, value and what was expected for each kind of bad line, and RecordedSpat's unknown and stale signals.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cosim/spat_feed.hpp"
#include "../error_of.hpp"
#include "signal_fixtures.hpp"

namespace eco::cosim {
namespace {

namespace fs = std::filesystem;
using eco::test::errorOf;
using fixture::actuatedProgram;
using fixture::fixedProgram;

SpatOptions options() {
  SpatOptions o;
  o.horizon_s = 120.0;
  o.yellow_entry_decel_mps2 = 4.5;
  return o;
}

SignalAhead ahead(const SignalProgram& p, double distance_m) {
  SignalAhead a;
  a.tls_id = p.tls_id;
  a.link_index = 0;
  a.distance_m = distance_m;
  a.state = p.phases[p.current_phase].state[0];
  a.program = p;
  return a;
}

// A file under the test's temporary folder with these lines.
std::string feedFile(const std::string& name, const std::vector<std::string>& lines) {
  const fs::path dir = fs::temp_directory_path() / "eco_test_spat_feed";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream f(p);
  for (const auto& l : lines) f << l << "\n";
  return p.string();
}

void expectSameWindows(const SignalWindows& a, const SignalWindows& b) {
  EXPECT_EQ(a.state_now, b.state_now);
  EXPECT_EQ(a.yellow_as_green, b.yellow_as_green);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].green, b.events[k].green);
    EXPECT_EQ(a.events[k].min_end_s, b.events[k].min_end_s);
    EXPECT_EQ(a.events[k].max_end_s, b.events[k].max_end_s);
    EXPECT_EQ(a.events[k].likely_end_s, b.events[k].likely_end_s);
    EXPECT_EQ(a.events[k].confidence, b.events[k].confidence);
  }
  ASSERT_EQ(a.green.size(), b.green.size());
  for (size_t k = 0; k < a.green.size(); ++k) {
    EXPECT_EQ(a.green[k].start_s, b.green[k].start_s);
    EXPECT_EQ(a.green[k].end_s, b.green[k].end_s);
  }
}

// What the live forecast sent at t_s, written as a feed and read back.
SpatFeed recordedAt(const std::string& name, const std::vector<SignalAhead>& signals, double t_s, double speed_mps) {
  const std::string path = feedFile(name, {});
  LiveSpat live;
  SpatFeedWriter writer(path);
  SpatRecorder recorder(live, writer);
  recorder.forecast(signals, t_s, speed_mps, options());
  writer.close();
  return readSpatFeed(path);
}

TEST(SpatFeed, ARecordedMessageGivesTheLiveWindowsAtAnySpeed) {
  // An actuated green 12 s old with learned-free bounds, and a fixed-time yellow with 3 s left.
  const std::vector<SignalAhead> signals = {ahead(actuatedProgram(0, 12.0, 1.0), 60.0),
                                            ahead(fixedProgram(1, 3.0), 25.0)};
  const double t = 1234.5;
  const SpatFeed feed = recordedAt("live.jsonl", signals, t, 10.0);
  ASSERT_EQ(feed.size(), 2u);
  // The replay judges the yellows against its own car: at 16 m/s the fixed-time yellow 25 m ahead cannot be
  // stopped for (16^2 / 6 = 42.7 m), at 5 m/s it can.
  for (double speed : {16.0, 5.0}) {
    RecordedSpat recorded(feed, "live.jsonl", 1.0);
    const auto want = forecastSignals(signals, t, speed, options());
    const auto got = recorded.forecast(signals, t, speed, options());
    ASSERT_EQ(got.size(), want.size());
    for (size_t k = 0; k < got.size(); ++k) expectSameWindows(got[k], want[k]);
    EXPECT_EQ(got[1].yellow_as_green, speed > 10.0);
    EXPECT_TRUE(got[1].exact);
    EXPECT_FALSE(got[0].exact);
    EXPECT_EQ(recorded.unknownReads(), 0);
  }
}

TEST(SpatFeed, LearnedConfidenceSurvivesTheRecord) {
  SpatHistory h;
  double t = 0.0;
  for (int c = 0; c < 5; ++c) {
    for (int j = 0; j < 4; ++j) {
      h.observe(actuatedProgram(j, 0.0, 0.0), t);
      t += j == 0 ? 22.0 : j == 2 ? 17.0 : (j == 1 ? 4.0 : 2.0);
    }
  }
  const SignalProgram p = actuatedProgram(0, 3.0, 7.0);
  h.observe(p, t);
  const auto phases = phaseEvents(p, 0, t, options(), &h);
  ASSERT_GE(phases.size(), 3u);
  EXPECT_LT(phases[0].confidence, 1.0);
  EXPECT_GT(phases[0].confidence, 0.0);
  const std::string line = spatMessageLine(SpatMessage{t, "A", {{0, phases}}});
  const SpatFeed feed = readSpatFeed(feedFile("learned.jsonl", {line}));
  const auto& back = feed.at({"A", 0}).phases.front();
  ASSERT_EQ(back.size(), phases.size());
  for (size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].state, phases[k].state);
    EXPECT_EQ(back[k].min_end_s, phases[k].min_end_s);
    EXPECT_EQ(back[k].max_end_s, phases[k].max_end_s);
    EXPECT_EQ(back[k].likely_end_s, phases[k].likely_end_s);
    EXPECT_EQ(back[k].confidence, phases[k].confidence);  // doubles round-trip exactly
  }
  EXPECT_EQ(back[0].start_s, t - 3.0);
  EXPECT_TRUE(std::isnan(back[1].start_s));
}

TEST(SpatFeed, ReadsJ2735AndPlainNamesAndIgnoresOtherKeys) {
  const std::string path = feedFile(
      "good.jsonl",
      {R"({"time": 10, "intersection": "J1", "revision": 3, "states": [{"signalGroup": 2, "state-time-speed": [)"
       R"({"eventState": "protected-Movement-Allowed", "timing": {"startTime": 0, "minEndTime": 12, "maxEndTime": 20,)"
       R"( "likelyTime": 15, "confidence": 0.6}}, {"eventState": "yellow", "timing": {"minEndTime": 15,)"
       R"( "maxEndTime": 23, "likelyTime": 18, "confidence": 0.5}}]}]})",
       "",
       R"({"time": 10.5, "intersection": "J1", "states": [{"signalGroup": 2, "state-time-speed": [)"
       R"({"eventState": "stop-And-Remain", "timing": {"minEndTime": 40, "maxEndTime": 40, "likelyTime": 40,)"
       R"( "confidence": 1}}]}]})"});
  const SpatFeed feed = readSpatFeed(path);
  const SpatTrack& t = feed.at({"J1", 2});
  ASSERT_EQ(t.time_s.size(), 2u);
  EXPECT_EQ(t.time_s[1], 10.5);
  ASSERT_EQ(t.phases[0].size(), 2u);
  EXPECT_EQ(t.phases[0][0].state, 'G');
  EXPECT_EQ(t.phases[0][0].start_s, 0.0);
  EXPECT_EQ(t.phases[0][1].state, 'y');
  EXPECT_EQ(t.phases[0][1].likely_end_s, 18.0);
  EXPECT_EQ(t.phases[1][0].state, 'r');
  for (char c : std::string("GgsoOyYru")) EXPECT_EQ(stateOfName(eventStateName(c)), c);
}

// The error of reading a one-line feed whose line is `line`.
std::string badLine(const std::string& line) { return errorOf([&] { readSpatFeed(feedFile("bad.jsonl", {line})); }); }

const std::string kEvent =
    R"({"eventState": "green", "timing": {"minEndTime": 12, "maxEndTime": 20, "likelyTime": 15, "confidence": 0.5}})";
std::string message(const std::string& event = kEvent, const std::string& group = "2", const std::string& time = "10") {
  return R"({"time": )" + time + R"(, "intersection": "J1", "states": [{"signalGroup": )" + group +
         R"(, "state-time-speed": [)" + event + "]}]}";
}

TEST(SpatFeed, EachBadLineNamesFileLineFieldValueAndExpectation) {
  EXPECT_EQ(badLine(message()), "");
  const std::string at = "bad.jsonl:1: ";
  struct Case {
    std::string line, says;
  };
  const std::vector<Case> cases = {
      {message().substr(0, 12), "not one JSON object"},  // a line cut off after its time
      {"[1, 2]", "the line = [1,2]: expected an object {time, intersection, states}"},
      {R"({"intersection": "J1", "states": []})", "time is missing: expected a time in seconds"},
      {message(kEvent, "2", "\"soon\""), R"(time = "soon": expected a time in seconds)"},
      {message(kEvent, "2", "2e9"), "time = 2000000000.0: expected a time in seconds"},
      {R"({"time": 1, "intersection": "", "states": []})", R"(intersection = "": expected the signal's id)"},
      {R"({"time": 1, "intersection": "J1", "states": []})", "states = []: expected a non-empty array"},
      {message(kEvent, "-1"), "states[0].signalGroup = -1: expected SUMO's link index"},
      {message(kEvent, "1.5"), "states[0].signalGroup = 1.5: expected SUMO's link index"},
      {R"({"time": 1, "intersection": "J1", "states": [{"signalGroup": 2, "state-time-speed": [)" + kEvent +
           R"(]}, {"signalGroup": 2, "state-time-speed": [)" + kEvent + "]}]}",
       "states[1].signalGroup = 2: expected each signal group once"},
      {message("", "2"), "states[0].state-time-speed = []: expected a non-empty array of movement events"},
      {message(R"({"eventState": "purple", "timing": {}})"),
       R"(states[0].state-time-speed[0].eventState = "purple": expected one of protected-Movement-Allowed)"},
      {message(R"({"eventState": "red"})"), "states[0].state-time-speed[0].timing is missing: expected an object"},
      {message(R"({"eventState": "red", "timing": 3})"), "states[0].state-time-speed[0].timing = 3: expected an object"},
      {message(R"({"eventState": "red", "timing": {"maxEndTime": 1, "likelyTime": 1, "confidence": 1}})"),
       "states[0].state-time-speed[0].timing.minEndTime is missing: expected a time"},
      {message(R"({"eventState": "red", "timing": {"minEndTime": 5, "maxEndTime": 4, "likelyTime": 4, "confidence": 1}})"),
       "timing.maxEndTime = 4: expected at least minEndTime 5.0"},
      {message(R"({"eventState": "red", "timing": {"minEndTime": 5, "maxEndTime": 9, "likelyTime": 10, "confidence": 1}})"),
       "timing.likelyTime = 10: expected within [minEndTime, maxEndTime]"},
      {message(R"({"eventState": "red", "timing": {"minEndTime": 5, "maxEndTime": 9, "likelyTime": 6, "confidence": 1.5}})"),
       "timing.confidence = 1.5: expected a probability in [0, 1]"},
      {message(R"({"eventState": "red", "timing": {"startTime": 7, "minEndTime": 5, "maxEndTime": 9, "likelyTime": 6, "confidence": 1}})"),
       "timing.startTime = 7: expected at most minEndTime 5.0"},
      {message(kEvent + R"(, {"eventState": "red", "timing": {"minEndTime": 11, "maxEndTime": 30, "likelyTime": 20, "confidence": 1}})"),
       "states[0].state-time-speed[1].timing.minEndTime = 11: expected at least the previous event's minEndTime 12.0"},
  };
  for (const Case& c : cases) {
    const std::string e = badLine(c.line);
    EXPECT_EQ(e.rfind(fs::temp_directory_path().string(), 0), 0u) << e;  // the file's path first
    EXPECT_NE(e.find(at), std::string::npos) << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << "line: " << c.line << "\nerror: " << e;
  }
}

TEST(SpatFeed, LinesOutOfOrderOrRepeatedAreErrorsNamingBothLines) {
  const std::string late = errorOf([&] { readSpatFeed(feedFile("order.jsonl", {message(kEvent, "2", "10"), message(kEvent, "3", "9")})); });
  EXPECT_NE(late.find("order.jsonl:2: time = 9: expected no earlier than line 1's 10"), std::string::npos) << late;
  const std::string twice = errorOf([&] { readSpatFeed(feedFile("twice.jsonl", {message(), message()})); });
  EXPECT_NE(twice.find("twice.jsonl:2: intersection 'J1' signal group 2 at time 10.0 was given on line 1 already"),
            std::string::npos)
      << twice;
  const std::string missing = errorOf([&] { readSpatFeed("/nonexistent/feed.jsonl"); });
  EXPECT_NE(missing.find("/nonexistent/feed.jsonl"), std::string::npos) << missing;
}

TEST(SpatFeed, UnknownAndStaleSignalsGetNoGreen) {
  const SignalProgram p = fixedProgram(0, 10.0);  // green now
  const std::vector<SignalAhead> signals = {ahead(p, 100.0)};
  const SpatFeed feed = recordedAt("stale.jsonl", signals, 50.0, 10.0);
  RecordedSpat recorded(feed, "stale.jsonl", 1.0);
  // Before the first message, and 1.5 s after it (older than the 1 s limit): unknown, the light as seen.
  for (double t : {49.0, 51.5}) {
    const auto w = recorded.forecast(signals, t, 10.0, options());
    ASSERT_EQ(w.size(), 1u);
    EXPECT_TRUE(w[0].green.empty());
    EXPECT_TRUE(w[0].phases.empty());
    EXPECT_EQ(w[0].state_now, 'G');
  }
  EXPECT_EQ(recorded.unknownReads(), 2);
  // 0.8 s after it: the message holds (fixed-time: the same windows the live program gives then).
  const auto fresh = recorded.forecast(signals, 50.8, 10.0, options());
  ASSERT_FALSE(fresh[0].green.empty());
  EXPECT_DOUBLE_EQ(fresh[0].green[0].end_s, 60.0 + 10.0 / (2.0 * 4.5));  // the green, then the permissive yellow
  // A signal the feed does not know at all.
  SignalProgram other = p;
  other.tls_id = "X";
  EXPECT_TRUE(recorded.forecast({ahead(other, 50.0)}, 50.0, 10.0, options())[0].green.empty());
  EXPECT_EQ(recorded.unknownReads(), 3);
}

TEST(SpatFeed, PhasesThatEndedAreDroppedFromAnOlderMessage) {
  // A message at t = 10: green until 12 (exact), yellow until 16, red until 40, green until 70.
  const std::string line = R"({"time": 10, "intersection": "F", "states": [{"signalGroup": 0, "state-time-speed": [)"
                           R"({"eventState": "green", "timing": {"startTime": 0, "minEndTime": 12, "maxEndTime": 12, "likelyTime": 12, "confidence": 1}},)"
                           R"({"eventState": "yellow", "timing": {"minEndTime": 16, "maxEndTime": 16, "likelyTime": 16, "confidence": 1}},)"
                           R"({"eventState": "red", "timing": {"minEndTime": 40, "maxEndTime": 40, "likelyTime": 40, "confidence": 1}},)"
                           R"({"eventState": "green", "timing": {"minEndTime": 70, "maxEndTime": 70, "likelyTime": 70, "confidence": 1}}]}]})";
  const SpatFeed feed = readSpatFeed(feedFile("older.jsonl", {line}));
  SpatOptions o = options();
  o.chance = false;
  RecordedSpat recorded(feed, "older.jsonl", 5.0);
  // At 13 s the green has ended: the yellow runs (its start not known), far from the line it is red.
  const auto w = recorded.forecast({ahead(fixedProgram(1, 3.0), 200.0)}, 13.0, 10.0, o);
  ASSERT_EQ(w[0].phases.size(), 3u);
  EXPECT_EQ(w[0].state_now, 'y');
  EXPECT_TRUE(std::isnan(w[0].phases[0].start_s));
  ASSERT_EQ(w[0].green.size(), 1u);
  EXPECT_EQ(w[0].green[0].start_s, 40.0);
  EXPECT_EQ(w[0].green[0].end_s, 70.0);
}

TEST(SpatFeed, TheWriterWritesAGroupWhenItChangesAndEveryHalfSecond) {
  const std::string path = feedFile("writer.jsonl", {});
  {
    SpatFeedWriter writer(path);
    SignalWindows w;
    w.tls_id = "F";
    w.link_index = 0;
    w.phases = {PhaseEvent{'G', 0.0, 30.0, 30.0, 30.0, 1.0}};
    for (int k = 0; k <= 10; ++k) writer.add(k * 0.1, {w, w});  // twice per step, written once
    w.phases[0].min_end_s = 29.0;
    writer.add(1.1, {w});
    writer.close();
  }
  const SpatFeed feed = readSpatFeed(path);
  const std::vector<double> times = feed.at({"F", 0}).time_s;
  ASSERT_EQ(times.size(), 4u);  // 0, 0.5 (refresh), 1.0 (refresh), 1.1 (changed)
  EXPECT_DOUBLE_EQ(times[1], 0.5);
  EXPECT_DOUBLE_EQ(times[2], 1.0);
  EXPECT_DOUBLE_EQ(times[3], 1.1);
  EXPECT_NE(errorOf([] { SpatFeedWriter("/nonexistent/dir/feed.jsonl"); }).find("/nonexistent/dir/feed.jsonl: cannot write"),
            std::string::npos);
}

}  // namespace
}  // namespace eco::cosim
