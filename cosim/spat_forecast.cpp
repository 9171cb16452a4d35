#include "cosim/spat_forecast.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace eco::cosim {
namespace {

// The message of one phase: a running sum of the phases' bounds, likely durations and variances, relative
// to t_now (spat_forecast.hpp), and the phase events it gives.
class PhaseSums {
 public:
  explicit PhaseSums(double t_now_s) : t_now_s_(t_now_s) {}
  // A phase after the first two whose state is the previous one's, and not a yellow, extends it (the yellow
  // rule reads it the same: it looks at a yellow, the phase before it and which one comes first).
  void push(char state, double mn, double mx, double likely, double var, double start_s = kUnknownStart_s) {
    e_ += mn;
    l_ += mx;
    lk_ += likely;
    v_ += var;
    if (events_.size() >= 2 && events_.back().state == state && !isYellowState(state)) events_.pop_back();
    PhaseEvent ev;
    ev.state = state;
    ev.start_s = start_s;
    ev.min_end_s = t_now_s_ + e_;
    ev.max_end_s = t_now_s_ + l_;
    ev.likely_end_s = t_now_s_ + std::clamp(lk_, e_, l_);
    ev.confidence = v_ > 1e-12 ? std::erf(kLikelyTolerance_s / std::sqrt(2.0 * v_)) : 1.0;
    events_.push_back(ev);
  }
  double earliest_s() const { return e_; }  // the last phase's earliest end, after t_now
  std::vector<PhaseEvent>& events() { return events_; }

 private:
  double t_now_s_;
  double e_ = 0.0, l_ = 0.0, lk_ = 0.0, v_ = 0.0;
  std::vector<PhaseEvent> events_;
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

// Likely duration and variance of a phase lasting mn .. mx s, from the durations seen at least at_least_s
// long (spat_forecast.hpp); nominal_s when none was seen.
void likelyDuration(const SpatHistory* history, const std::string& tls, int phase, double at_least_s, double mn,
                    double mx, double nominal_s, double* likely_s, double* var_s2) {
  const double s0 = (mx - mn) / std::sqrt(12.0);
  if (mx - mn < 1e-9) {
    *likely_s = mn;
    *var_s2 = 0.0;
    return;
  }
  const PhaseStats st = history ? history->stats(tls, phase, at_least_s) : PhaseStats{};
  *likely_s = std::clamp(st.n > 0 ? st.mean_s : nominal_s, mn, mx);
  *var_s2 = st.var_s2 + s0 * s0 / (st.n + 1);
}

// How much longer a running green holds for a car that passes the link's detector by the next switch
// (spat_forecast.hpp, the car's own extension); 0 where the link has no detector known.
double ownExtension_s(const SignalProgram& program, int link_index) {
  if (program.type != SignalProgramType::kActuated) return 0.0;
  if (link_index >= static_cast<int>(program.detector_lead_s.size())) return 0.0;
  const double lead_s = program.detector_lead_s[link_index];
  return lead_s > 0.0 ? std::min(lead_s, std::max(program.max_gap_s, 0.0)) : 0.0;
}

// The running phase's event: its remaining time's bounds, and its start where known.
void runningPhase(const SignalProgram& program, int link_index, double t_now_s, const SpatHistory* history,
                  PhaseSums* out) {
  const SignalPhase& ph0 = program.phases[program.current_phase];
  const bool exact = program.type == SignalProgramType::kFixedTime;
  const double to_switch = std::max(0.0, program.time_to_next_switch_s);
  double rem_min = to_switch, rem_max = to_switch, likely = to_switch, var = 0.0;
  double start_s = exact ? t_now_s - (ph0.duration_s - to_switch) : kUnknownStart_s;
  if (!exact) {
    const double spent = program.elapsed_known ? program.elapsed_in_phase_s : 0.0;
    if (program.elapsed_known) {
      rem_min = std::max(rem_min, ph0.min_duration_s - spent);
      rem_max = std::max(rem_min, ph0.max_duration_s - spent);
      start_s = t_now_s - spent;
    } else {
      rem_max = std::max(rem_min, ph0.max_duration_s);
    }
    // What is learned of the phase applies when the time spent in it is known.
    likelyDuration(program.elapsed_known ? history : nullptr, program.tls_id, program.current_phase, spent,
                   rem_min + spent, rem_max + spent, rem_min + spent, &likely, &var);
    likely -= spent;
  }
  out->push(ph0.state[link_index], rem_min, rem_max, likely, var, start_s);
}

// The crossing intervals, consecutive ones of equal colour merged: an interval pushed after one of its
// colour extends it to its own end.
class IntervalList {
 public:
  void push(bool green, const PhaseEvent& end) {
    if (!events_.empty() && events_.back().green == green) events_.pop_back();
    events_.push_back({green, end.min_end_s, end.max_end_s, end.likely_end_s, end.confidence});
  }
  // An exact end entry_s after `from`'s end (a permissive yellow's entry time).
  void pushAfter(bool green, const PhaseEvent& from, double entry_s) {
    PhaseEvent e = from;
    e.min_end_s += entry_s;
    e.max_end_s += entry_s;
    e.likely_end_s += entry_s;
    push(green, e);
  }
  std::vector<SpatEvent>& events() { return events_; }

 private:
  std::vector<SpatEvent> events_;
};

// The yellow rule (spat_forecast.hpp) over a message: cannot_stop, whether the car cannot stop before the
// line now; entry_s, the permissive yellow's entry time (0: none). Stops after the first interval whose
// earliest end passes the horizon.
std::vector<SpatEvent> crossingIntervals(const std::vector<PhaseEvent>& phases, double t_now_s, bool cannot_stop,
                                         double entry_s, double horizon_s) {
  IntervalList out;
  const PhaseEvent& p0 = phases.front();
  const char c0 = p0.state;
  // In a running yellow the time already elapsed counts against the entry time (unknown start: none of it
  // is left).
  if (isYellowState(c0) && !cannot_stop && entry_s > 0.0) {
    const double elapsed = std::isnan(p0.start_s) ? entry_s : t_now_s - p0.start_s;
    const double entry = std::min(std::max(entry_s - elapsed, 0.0), p0.min_end_s - t_now_s);
    out.push(true, PhaseEvent{c0, kUnknownStart_s, t_now_s + entry, t_now_s + entry, t_now_s + entry, 1.0});
    out.push(false, p0);
  } else {
    out.push(isGreenState(c0) || (isYellowState(c0) && cannot_stop), p0);
  }
  for (size_t i = 1; i < phases.size(); ++i) {
    const PhaseEvent& prev = phases[i - 1];
    const char c = phases[i].state;
    // The yellow right after the running green is judged like the running one (the car may be past the
    // point of stopping when it shows); any other yellow that ends a green is green for its permissive
    // entry time, and red after it.
    const bool g = isGreenState(c) || (isYellowState(c) && i == 1 && isGreenState(c0) && cannot_stop);
    if (!g && isYellowState(c) && isGreenState(prev.state) && entry_s > 0.0) {
      out.pushAfter(true, prev, std::min(entry_s, phases[i].min_end_s - prev.min_end_s));
      out.push(false, phases[i]);
    } else {
      out.push(g, phases[i]);
    }
  }
  std::vector<SpatEvent>& ev = out.events();
  for (size_t k = 0; k < ev.size(); ++k) {
    if (ev[k].min_end_s - t_now_s > horizon_s) {
      ev.resize(k + 1);
      break;
    }
  }
  return ev;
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

std::vector<PhaseEvent> phaseEvents(const SignalProgram& program, int link_index, double t_now_s,
                                    const SpatOptions& options, const SpatHistory* history) {
  checkProgram(program, link_index);
  const int n = static_cast<int>(program.phases.size());
  const bool exact = program.type == SignalProgramType::kFixedTime;
  const int j0 = program.current_phase;
  PhaseSums sums(t_now_s);
  runningPhase(program, link_index, t_now_s, history, &sums);
  // The following phases until the earliest start passes the horizon. The cap on phases only guards
  // against programs of zero-length phases.
  for (int i = 1; i < 100000 && sums.earliest_s() <= options.horizon_s; ++i) {
    const int j = (j0 + i) % n;
    const SignalPhase& ph = program.phases[j];
    const double mn = exact ? ph.duration_s : ph.min_duration_s;
    const double mx = exact ? ph.duration_s : ph.max_duration_s;
    double likely = mn, var = 0.0;
    if (!exact) likelyDuration(history, program.tls_id, j, 0.0, mn, mx, ph.duration_s, &likely, &var);
    sums.push(ph.state[link_index], mn, mx, likely, var);
  }
  return std::move(sums.events());
}

SignalWindows signalWindows(const std::string& tls_id, int link_index, std::vector<PhaseEvent> phases, bool exact,
                            double t_now_s, double distance_m, double speed_mps, const SpatOptions& options,
                            double own_extension_s) {
  if (phases.empty()) throw std::invalid_argument("SPaT: signal '" + tls_id + "': a message without phases");
  SignalWindows w;
  w.tls_id = tls_id;
  w.link_index = link_index;
  w.distance_m = distance_m;
  w.exact = exact;
  w.state_now = phases.front().state;
  // The yellow rule, judged once against the car's present speed and distance.
  const double a = std::max(options.comfortable_decel_mps2, 1e-3);
  const bool cannot_stop = speed_mps * speed_mps / (2.0 * a) >= distance_m;
  w.yellow_as_green = isYellowState(w.state_now) && cannot_stop;
  const double y = yellowEntry_s(speed_mps, options.yellow_entry_decel_mps2);
  w.events = crossingIntervals(phases, t_now_s, cannot_stop, y, options.horizon_s);
  // The car's own extension of a running green: E + min(lead, max-gap), or the permissive yellow's E + entry
  // where that is later, never both (a car late for the detector meets the yellow at E).
  if (own_extension_s > 0.0 && isGreenState(w.state_now) && w.events.front().green) {
    SpatEvent& g = w.events.front();
    g.min_end_s = std::max(g.min_end_s, std::min(phases.front().max_end_s, phases.front().min_end_s + own_extension_s));
    g.likely_end_s = std::max(g.likely_end_s, g.min_end_s);
    g.max_end_s = std::max(g.max_end_s, g.min_end_s);
  }
  w.green = greenWindows(w.events, t_now_s, options);
  w.phases = std::move(phases);
  return w;
}

SignalWindows forecastSignal(const SignalProgram& program, int link_index, double t_now_s, double distance_m,
                             double speed_mps, const SpatOptions& options, const SpatHistory* history) {
  return signalWindows(program.tls_id, link_index, phaseEvents(program, link_index, t_now_s, options, history),
                       program.type == SignalProgramType::kFixedTime, t_now_s, distance_m, speed_mps, options,
                       ownExtension_s(program, link_index));
}

std::vector<SignalWindows> LiveSpat::forecast(const std::vector<SignalAhead>& ahead, double t_now_s,
                                              double speed_mps, const SpatOptions& options) {
  std::vector<SignalWindows> out;
  out.reserve(ahead.size());
  for (const auto& a : ahead) {
    history_.observe(a.program, t_now_s);
    out.push_back(forecastSignal(a.program, a.link_index, t_now_s, a.distance_m, speed_mps, options, &history_));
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
