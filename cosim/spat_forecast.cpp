#include "cosim/spat_forecast.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace eco::cosim {
namespace {

// A block of equal colour for the ego's link (spat_forecast.hpp): its duration's bounds, likely value and
// variance.
struct Block {
  bool green;
  double min_s, max_s, likely_s, var_s2;
};

void addWindow(std::vector<eco::route::GreenWindow>& out, double a, double b, double lo, double hi) {
  a = std::max(a, lo);
  b = std::min(b, hi);
  if (b <= a) return;
  if (!out.empty() && a <= out.back().end_s + 1e-9) {
    out.back().end_s = std::max(out.back().end_s, b);
  } else {
    out.push_back({a, b});
  }
}

void checkProgram(const SignalProgram& program, int link_index) {
  const int n = static_cast<int>(program.phases.size());
  if (n == 0) throw std::invalid_argument("SPaT forecast: signal '" + program.tls_id + "' has no phases");
  if (program.current_phase < 0 || program.current_phase >= n) {
    throw std::invalid_argument("SPaT forecast: signal '" + program.tls_id + "': current phase " +
                                std::to_string(program.current_phase) + " is outside its " + std::to_string(n) +
                                " phases");
  }
  for (const auto& ph : program.phases) {
    if (link_index < 0 || link_index >= static_cast<int>(ph.state.size())) {
      throw std::invalid_argument("SPaT forecast: signal '" + program.tls_id + "': link index " +
                                  std::to_string(link_index) + " is outside the state '" + ph.state + "'");
    }
  }
}

// Likely duration and variance of a phase lasting mn .. mx s, from the durations seen longer than
// at_least_s (spat_forecast.hpp); nominal_s when none was seen.
void likelyDuration(const SpatHistory* history, const std::string& tls, int phase, double at_least_s, double mn,
                    double mx, double nominal_s, double* likely_s, double* var_s2) {
  const double s0 = 0.5 * (mx - mn);
  if (mx - mn < 1e-9) {
    *likely_s = mn;
    *var_s2 = 0.0;
    return;
  }
  const PhaseStats st = history ? history->stats(tls, phase, at_least_s) : PhaseStats{};
  *likely_s = std::clamp(st.n > 0 ? st.mean_s : nominal_s, mn, mx);
  *var_s2 = st.var_s2 + s0 * s0 / (st.n + 1);
}

class BlockList {
 public:
  void push(bool green, double mn, double mx, double likely, double var) {
    if (!blocks_.empty() && blocks_.back().green == green) {
      Block& b = blocks_.back();
      b.min_s += mn;
      b.max_s += mx;
      b.likely_s += likely;
      b.var_s2 += var;
    } else {
      blocks_.push_back({green, mn, mx, likely, var});
    }
  }
  const std::vector<Block>& blocks() const { return blocks_; }

 private:
  std::vector<Block> blocks_;
};

// The running phase's remaining time as blocks (with the permissive yellow of SpatOptions).
void runningBlocks(const SignalProgram& program, const SignalWindows& w, bool cannot_stop, double entry_s,
                   const SpatHistory* history, BlockList* out) {
  const SignalPhase& ph0 = program.phases[program.current_phase];
  const char c0 = w.state_now;
  const bool green0 = isGreenState(c0) || (isYellowState(c0) && cannot_stop);
  const double to_switch = std::max(0.0, program.time_to_next_switch_s);
  double rem_min = to_switch, rem_max = to_switch, likely = to_switch, var = 0.0;
  if (!w.exact) {
    const double spent = program.elapsed_known ? program.elapsed_in_phase_s : 0.0;
    if (program.elapsed_known) {
      rem_min = std::max(rem_min, ph0.min_duration_s - spent);
      rem_max = std::max(rem_min, ph0.max_duration_s - spent);
    } else {
      rem_max = std::max(rem_min, ph0.max_duration_s);
    }
    // What is learned of the phase applies when the time spent in it is known.
    likelyDuration(program.elapsed_known ? history : nullptr, program.tls_id, program.current_phase, spent,
                   rem_min + spent, rem_max + spent, rem_min + spent, &likely, &var);
    likely -= spent;
  }
  // Permissive yellow (SpatOptions::yellow_entry_decel_mps2). In a running yellow the time already elapsed
  // counts against the entry time (unknown elapsed time: none of it is left).
  if (isYellowState(c0) && !cannot_stop && entry_s > 0.0) {
    const double elapsed = w.exact ? ph0.duration_s - to_switch
                                   : (program.elapsed_known ? program.elapsed_in_phase_s : entry_s);
    const double entry = std::min(std::max(entry_s - elapsed, 0.0), rem_min);
    out->push(true, entry, entry, entry, 0.0);
    out->push(false, rem_min - entry, rem_max - entry, likely - entry, var);
  } else {
    out->push(green0, rem_min, rem_max, likely, var);
  }
}

// The message from the blocks: each block's end bounds, likely end and confidence.
std::vector<SpatEvent> eventsOf(const std::vector<Block>& blocks, double t_now_s, double horizon_s) {
  std::vector<SpatEvent> events;
  double e = 0.0, l = 0.0, lk = 0.0, v = 0.0;
  for (const Block& b : blocks) {
    e += b.min_s;
    l += b.max_s;
    lk += b.likely_s;
    v += b.var_s2;
    SpatEvent ev;
    ev.green = b.green;
    ev.min_end_s = t_now_s + e;
    ev.max_end_s = t_now_s + l;
    ev.likely_end_s = t_now_s + std::clamp(lk, e, l);
    ev.confidence = v > 1e-12 ? std::erf(kLikelyTolerance_s / std::sqrt(2.0 * v)) : 1.0;
    events.push_back(ev);
    if (e > horizon_s) break;
  }
  return events;
}

// The spread s of a normal law whose P(|x - mean| <= kLikelyTolerance_s) is the confidence c (bisection).
double spreadOf(double confidence) {
  if (confidence >= 1.0 - 1e-12) return 0.0;
  double lo = 0.0, hi = 1e4;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erf(kLikelyTolerance_s / (std::sqrt(2.0) * mid)) > confidence) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// spreadOf, kept: a pure function of the confidence, whose values come back at every step (sums of the same
// phases' variances), while its bisection is a hundred erf calls (most of a forecast's time otherwise).
double keptSpreadOf(double confidence) {
  constexpr size_t kMaxKept = 4096;
  thread_local std::unordered_map<double, double> kept;
  if (std::isnan(confidence)) return spreadOf(confidence);
  const auto it = kept.find(confidence);
  if (it != kept.end()) return it->second;
  if (kept.size() >= kMaxKept) kept.clear();
  return kept[confidence] = spreadOf(confidence);
}

}  // namespace

std::vector<eco::route::GreenWindow> greenWindows(const std::vector<SpatEvent>& events, double t_now_s,
                                                  const SpatOptions& options) {
  std::vector<eco::route::GreenWindow> out;
  const double t_end = t_now_s + options.horizon_s;
  SpatEvent start{false, t_now_s, t_now_s, t_now_s, 1.0};  // the running interval began by now
  for (const SpatEvent& ev : events) {
    if (ev.green) {
      double a = start.max_end_s, b = ev.min_end_s;  // robust: certain green
      if (options.chance) {
        const double z = options.chance_z;
        a = std::clamp(start.likely_end_s + z * keptSpreadOf(start.confidence), start.min_end_s, start.max_end_s);
        b = std::clamp(ev.likely_end_s - z * keptSpreadOf(ev.confidence), ev.min_end_s, ev.max_end_s);
      }
      if (a < b) {
        addWindow(out, a, b, t_now_s, t_end);
      } else if (options.chance) {
        addWindow(out, a, a + kDepartureOnly_s, t_now_s, t_end);  // the DP's stop may leave at a
      }
    }
    start = ev;
    if (ev.min_end_s > t_end) break;
  }
  return out;
}

SignalWindows forecastSignal(const SignalProgram& program, int link_index, double t_now_s, double distance_m,
                             double speed_mps, const SpatOptions& options, const SpatHistory* history) {
  checkProgram(program, link_index);
  const int n = static_cast<int>(program.phases.size());
  SignalWindows w;
  w.tls_id = program.tls_id;
  w.link_index = link_index;
  w.distance_m = distance_m;
  w.exact = program.type == SignalProgramType::kFixedTime;
  const int j0 = program.current_phase;
  w.state_now = program.phases[j0].state[link_index];

  // The yellow rule, judged once against the car's present speed and distance.
  const double a = std::max(options.comfortable_decel_mps2, 1e-3);
  const bool cannot_stop = speed_mps * speed_mps / (2.0 * a) >= distance_m;
  w.yellow_as_green = isYellowState(w.state_now) && cannot_stop;
  const double y = options.yellow_entry_decel_mps2 > 0.0 ? speed_mps / (2.0 * options.yellow_entry_decel_mps2) : 0.0;

  BlockList blocks;
  runningBlocks(program, w, cannot_stop, y, history, &blocks);
  // The following phases until the earliest start passes the horizon. The cap on phases only guards
  // against programs of zero-length phases.
  double earliest = 0.0;
  for (const Block& b : blocks.blocks()) earliest += b.min_s;
  const char c0 = w.state_now;
  char c_prev = c0;
  for (int i = 1; i < 100000 && earliest <= options.horizon_s; ++i) {
    const int j = (j0 + i) % n;
    const SignalPhase& ph = program.phases[j];
    const char c = ph.state[link_index];
    // The yellow right after the running green is judged like the running one (the car may be past the
    // point of stopping when it shows); any other yellow that ends a green is green for its permissive
    // entry time, and red after it.
    const bool g = isGreenState(c) || (isYellowState(c) && i == 1 && isGreenState(c0) && cannot_stop);
    const double mn = w.exact ? ph.duration_s : ph.min_duration_s;
    const double mx = w.exact ? ph.duration_s : ph.max_duration_s;
    double likely = mn, var = 0.0;
    if (!w.exact) likelyDuration(history, program.tls_id, j, 0.0, mn, mx, ph.duration_s, &likely, &var);
    if (!g && isYellowState(c) && isGreenState(c_prev) && y > 0.0) {
      const double entry = std::min(y, mn);
      blocks.push(true, entry, entry, entry, 0.0);
      blocks.push(false, mn - entry, mx - entry, likely - entry, var);
    } else {
      blocks.push(g, mn, mx, likely, var);
    }
    c_prev = c;
    earliest += mn;
  }
  w.events = eventsOf(blocks.blocks(), t_now_s, options.horizon_s);
  w.green = greenWindows(w.events, t_now_s, options);
  return w;
}

std::vector<SignalWindows> LiveSpat::forecast(const std::vector<SignalAhead>& ahead, double t_now_s,
                                              double speed_mps) {
  std::vector<SignalWindows> out;
  out.reserve(ahead.size());
  for (const auto& a : ahead) {
    history_.observe(a.program, t_now_s);
    out.push_back(forecastSignal(a.program, a.link_index, t_now_s, a.distance_m, speed_mps, options_, &history_));
  }
  return out;
}

std::vector<SignalWindows> forecastSignals(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                           const SpatOptions& options) {
  std::vector<SignalWindows> out;
  out.reserve(ahead.size());
  for (const auto& a : ahead)
    out.push_back(forecastSignal(a.program, a.link_index, t_now_s, a.distance_m, speed_mps, options));
  return out;
}

bool isGreenAt(const SignalWindows& w, double t_s) {
  for (const auto& g : w.green) {
    if (t_s >= g.start_s && t_s < g.end_s) return true;
  }
  return false;
}

eco::route::SpatForecast toRouteForecast(const std::vector<SignalWindows>& windows, double t_now_s, double horizon_s) {
  eco::route::SpatForecast f;
  f.t_now_s = t_now_s;
  f.horizon_s = horizon_s;
  for (const auto& w : windows) {
    if (w.route_signal_id < 0) continue;
    const bool dup = std::any_of(f.signals.begin(), f.signals.end(),
                                 [&](const eco::route::SignalForecast& s) { return s.signal_id == w.route_signal_id; });
    if (dup) continue;  // the nearest reading of a signal wins
    eco::route::SignalForecast sig{w.route_signal_id, {}};
    for (const auto& g : w.green) {
      if (g.start_s >= t_now_s + horizon_s) break;
      sig.green.push_back({g.start_s, std::min(g.end_s, t_now_s + horizon_s)});
    }
    f.signals.push_back(sig);
  }
  return f;
}

}  // namespace eco::cosim
