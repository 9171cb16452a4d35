// libFuzzer target: the SPaT feed reader (cosim::readSpatFeed, what `ecodrive run --spat-feed` loads before
// SUMO starts), and RecordedSpat's windows of each signal it read, at its message times and between them, for
// a car near and far (the yellow rule both ways). Besides no crash and no sanitizer report, the windows of an
// accepted feed must be sorted, non-empty and inside [t, t + horizon].
#include <cstdlib>
#include <exception>
#include <vector>

#include "cosim/spat_feed.hpp"
#include "fuzz_input.hpp"

namespace {

void checkWindows(const eco::cosim::SignalWindows& w, double t_s, double horizon_s) {
  double end = t_s;
  for (const auto& g : w.green) {
    if (!(g.start_s >= end - 1e-9 && g.end_s > g.start_s && g.end_s <= t_s + horizon_s + 1e-9)) std::abort();
    end = g.end_s;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = eco::fuzz::writeScratch(data, size, ".jsonl");
  eco::cosim::SpatFeed feed;
  try {
    feed = eco::cosim::readSpatFeed(path);
  } catch (const std::exception&) {
    return 0;  // a clean rejection
  }
  eco::cosim::SpatOptions options;
  options.yellow_entry_decel_mps2 = 4.5;
  eco::cosim::RecordedSpat recorded(feed, path, 1.0);
  for (const auto& [key, track] : feed) {
    eco::cosim::SignalAhead a;
    a.tls_id = key.first;
    a.link_index = key.second;
    a.state = 'r';
    for (double t : track.time_s) {
      for (double dt : {0.0, 0.7}) {
        for (double distance_m : {5.0, 200.0}) {
          a.distance_m = distance_m;
          for (const auto& w : recorded.forecast({a}, t + dt, 12.0, options)) {
            checkWindows(w, t + dt, options.horizon_s);
          }
        }
      }
    }
  }
  return 0;
}
