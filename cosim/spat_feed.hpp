#pragma once
// A feed of recorded SPaT messages (docs/SPAT_FEED.md): JSON Lines, one message per intersection and time,
// close to SAE J2735 SPaT as decoded to JSON: for each signal group (SUMO's link index) its movement events
// (eventState, startTime, minEndTime, maxEndTime, likelyTime, confidence), times on the simulation clock.
//
// The messages hold the phases before the yellow rule (PhaseEvent, spat_forecast.hpp), so a replay judges
// each yellow against its own car's speed and distance, through signalWindows like the live forecast.
//
//  - readSpatFeed: the whole file, checked line by line (nlohmann-json); any bad line or field throws
//    std::invalid_argument naming the file, the line, the field, its value and what was expected.
//  - SpatFeedWriter: writes the messages a SpatSource produced (SpatRecorder wraps the source): a signal
//    group's message when it differs from the one last written, and at least every kSpatRecordRefresh_s, so
//    the latest message at or before any step is the one the source produced there.
//  - RecordedSpat: a SpatSource that reads the feed. For each signal ahead it takes the latest message of its
//    (intersection, signal group) at or before t_now, without the phases that certainly ended by then
//    (max end < t_now). A signal with no such message, or one older than the staleness limit, is unknown:
//    no green window over the whole horizon (the DP plans to stop at the line, and crosses only once a
//    fresh message says green), its state the light as the car sees it; the first unknown read of each
//    signal is reported on stderr, and unknownReads() counts them all.
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cosim/spat_forecast.hpp"

namespace eco::cosim {

// A recorded signal group's message is written again after this (s) even when unchanged: a replay with a
// staleness limit above it reads a fresh one at every step.
constexpr double kSpatRecordRefresh_s = 0.5;

// J2735's MovementPhaseState name of a SUMO link state, and back (plain green, yellow and red are read too).
// stateOfName throws std::invalid_argument listing the names it knows.
std::string eventStateName(char sumo_state);
char stateOfName(const std::string& name);

// One message: what an intersection sent at time_s for each of its signal groups.
struct SpatMessage {
  double time_s = 0.0;
  std::string intersection;                                // SUMO's tls id
  std::vector<std::pair<int, std::vector<PhaseEvent>>> groups;  // link index -> phases, the running one first
};

// One line of the feed (no newline).
std::string spatMessageLine(const SpatMessage& message);

// The messages of one (intersection, signal group), in time order.
struct SpatTrack {
  std::vector<double> time_s;
  std::vector<std::vector<PhaseEvent>> phases;
};
using SpatFeed = std::map<std::pair<std::string, int>, SpatTrack>;

// Reads and checks a whole feed file (times must not decrease from line to line; an intersection's signal
// group at most once per time). Throws std::invalid_argument "FILE:LINE: ..." on a bad line, and
// std::runtime_error naming the file when it cannot be read.
SpatFeed readSpatFeed(const std::string& path);

// Writes one line per intersection and time: the phases of the signals a source forecast at that time,
// each (intersection, signal group) once. Throws std::runtime_error naming the file when it cannot write.
class SpatFeedWriter {
 public:
  explicit SpatFeedWriter(const std::string& path);
  void add(double t_s, const std::vector<SignalWindows>& signals);
  void close();  // writes what is held and checks the file (throws naming it)

 private:
  void flush();
  std::string path_;
  std::ofstream f_;
  double t_s_ = 0.0;
  std::map<std::string, SpatMessage> held_;  // intersection -> the message of time t_s_
  std::set<std::pair<std::string, int>> held_groups_;
  std::map<std::pair<std::string, int>, std::pair<double, std::vector<PhaseEvent>>> written_;  // last time, phases
};

// A source whose forecasts are also written to a feed.
class SpatRecorder final : public SpatSource {
 public:
  SpatRecorder(SpatSource& source, SpatFeedWriter& writer) : source_(source), writer_(writer) {}
  // Writes the phases of the span asked for, of the first forecast at each time (SpatFeedWriter::add): a feed
  // for a replay that reads a longer span must be recorded over it.
  std::vector<SignalWindows> forecast(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                      const SpatOptions& options) override;

 private:
  SpatSource& source_;
  SpatFeedWriter& writer_;
};

// The recorded feed as the SPaT of the signals ahead (see the top of this file).
class RecordedSpat final : public SpatSource {
 public:
  // max_age_s: a message older than this is stale (ScenarioConfig::spat_feed_max_age_s).
  RecordedSpat(const SpatFeed& feed, std::string feed_name, double max_age_s)
      : feed_(feed), feed_name_(std::move(feed_name)), max_age_s_(max_age_s) {}
  std::vector<SignalWindows> forecast(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                      const SpatOptions& options) override;
  long unknownReads() const { return unknown_reads_; }

 private:
  SignalWindows unknown(const SignalAhead& a, double t_now_s, const char* why);
  const SpatFeed& feed_;
  std::string feed_name_;  // for the notes on stderr
  double max_age_s_;
  long unknown_reads_ = 0;
  std::set<std::pair<std::string, int>> reported_;
};

}  // namespace eco::cosim
