// The feed as a SpatSource and as a record of one (spat_feed.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cosim/spat_feed.hpp"

namespace eco::cosim {
namespace {

// A message this close after t_now (s) is taken as sent at t_now (times written by another tool may round).
constexpr double kSameTime_s = 1e-6;

// A signal whose every phase has min = max and full confidence is fixed-time.
bool exactPhases(const std::vector<PhaseEvent>& phases) {
  return std::all_of(phases.begin(), phases.end(), [](const PhaseEvent& p) {
    return p.min_end_s == p.max_end_s && p.likely_end_s == p.min_end_s && p.confidence == 1.0;
  });
}

bool samePhases(const std::vector<PhaseEvent>& a, const std::vector<PhaseEvent>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const PhaseEvent& x, const PhaseEvent& y) {
    const bool same_start = (std::isnan(x.start_s) && std::isnan(y.start_s)) || x.start_s == y.start_s;
    return x.state == y.state && same_start && x.min_end_s == y.min_end_s && x.max_end_s == y.max_end_s &&
           x.likely_end_s == y.likely_end_s && x.confidence == y.confidence;
  });
}

}  // namespace

SpatFeedWriter::SpatFeedWriter(const std::string& path) : path_(path), f_(path) {
  if (!f_) throw std::runtime_error(path + ": cannot write the SPaT feed");
}

void SpatFeedWriter::add(double t_s, const std::vector<SignalWindows>& signals) {
  if (t_s != t_s_) flush();
  t_s_ = t_s;
  for (const SignalWindows& w : signals) {
    const auto key = std::make_pair(w.tls_id, w.link_index);
    if (w.phases.empty() || !held_groups_.insert(key).second) continue;
    const auto last = written_.find(key);
    if (last != written_.end() && t_s - last->second.first < kSpatRecordRefresh_s &&
        samePhases(last->second.second, w.phases)) {
      continue;  // the message in the feed still holds
    }
    written_[key] = {t_s, w.phases};
    SpatMessage& m = held_[w.tls_id];
    m.time_s = t_s;
    m.intersection = w.tls_id;
    m.groups.emplace_back(w.link_index, w.phases);
  }
}

void SpatFeedWriter::flush() {
  for (const auto& [id, m] : held_) f_ << spatMessageLine(m) << '\n';
  held_.clear();
  held_groups_.clear();
  if (!f_) throw std::runtime_error(path_ + ": write failed (disk full?)");
}

void SpatFeedWriter::close() {
  flush();
  f_.close();
  if (!f_) throw std::runtime_error(path_ + ": write failed (disk full?)");
}

std::vector<SignalWindows> SpatRecorder::forecast(const std::vector<SignalAhead>& ahead, double t_now_s,
                                                  double speed_mps, const SpatOptions& options) {
  std::vector<SignalWindows> out = source_.forecast(ahead, t_now_s, speed_mps, options);
  writer_.add(t_now_s, out);
  return out;
}

SignalWindows RecordedSpat::unknown(const SignalAhead& a, double t_now_s, const char* why) {
  ++unknown_reads_;
  if (reported_.insert({a.tls_id, a.link_index}).second) {
    std::fprintf(stderr,
                 "ecodrive at t=%.1f s: SPaT feed %s %s signal %s link %d: no green planned there until a fresh "
                 "message comes\n",
                 t_now_s, feed_name_.c_str(), why, a.tls_id.c_str(), a.link_index);
  }
  SignalWindows w;
  w.tls_id = a.tls_id;
  w.link_index = a.link_index;
  w.distance_m = a.distance_m;
  w.state_now = a.state;
  w.exact = false;
  return w;
}

std::vector<SignalWindows> RecordedSpat::forecast(const std::vector<SignalAhead>& ahead, double t_now_s,
                                                  double speed_mps, const SpatOptions& options) {
  std::vector<SignalWindows> out;
  out.reserve(ahead.size());
  for (const SignalAhead& a : ahead) {
    const auto it = feed_.find({a.tls_id, a.link_index});
    if (it == feed_.end()) {
      out.push_back(unknown(a, t_now_s, "has no message for"));
      continue;
    }
    const SpatTrack& track = it->second;
    const auto after = std::upper_bound(track.time_s.begin(), track.time_s.end(), t_now_s + kSameTime_s);
    if (after == track.time_s.begin()) {
      out.push_back(unknown(a, t_now_s, "has no message yet for"));
      continue;
    }
    const size_t k = static_cast<size_t>(after - track.time_s.begin()) - 1;
    if (t_now_s - track.time_s[k] > max_age_s_) {
      out.push_back(unknown(a, t_now_s, "has only a stale message for"));
      continue;
    }
    // The phases that certainly ended by now are gone; the start of the one now first is then not known.
    const std::vector<PhaseEvent>& all = track.phases[k];
    const auto first = std::find_if(all.begin(), all.end(), [&](const PhaseEvent& p) { return p.max_end_s >= t_now_s; });
    if (first == all.end()) {
      out.push_back(unknown(a, t_now_s, "has only ended phases for"));
      continue;
    }
    std::vector<PhaseEvent> phases(first, all.end());
    if (first != all.begin()) phases.front().start_s = kUnknownStart_s;
    const bool exact = exactPhases(phases);
    out.push_back(signalWindows(a.tls_id, a.link_index, std::move(phases), exact, t_now_s, a.distance_m, speed_mps,
                                options));
  }
  return out;
}

}  // namespace eco::cosim
