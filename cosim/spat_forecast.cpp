#include "cosim/spat_forecast.hpp"

#include <algorithm>
#include <stdexcept>

namespace eco::cosim {
namespace {

struct Block {
  bool green;
  double min_s, max_s;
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

}  // namespace

SignalWindows forecastSignal(const SignalProgram& program, int link_index, double t_now_s, double distance_m,
                             double speed_mps, const SpatOptions& options) {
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

  std::vector<Block> blocks;
  auto push = [&blocks](bool green, double mn, double mx) {
    if (!blocks.empty() && blocks.back().green == green) {
      blocks.back().min_s += mn;
      blocks.back().max_s += mx;
    } else {
      blocks.push_back({green, mn, mx});
    }
  };

  // The running phase.
  const char c0 = w.state_now;
  const bool green0 = isGreenState(c0) || (isYellowState(c0) && cannot_stop);
  w.yellow_as_green = isYellowState(c0) && cannot_stop;
  const SignalPhase& ph0 = program.phases[j0];
  const double to_switch = std::max(0.0, program.time_to_next_switch_s);
  double rem_min = to_switch, rem_max = to_switch;
  if (!w.exact) {
    if (program.elapsed_known) {
      rem_min = std::max(rem_min, ph0.min_duration_s - program.elapsed_in_phase_s);
      rem_max = std::max(rem_min, ph0.max_duration_s - program.elapsed_in_phase_s);
    } else {
      rem_max = std::max(rem_min, ph0.max_duration_s);
    }
  }
  // Permissive yellow (SpatOptions::yellow_entry_decel_mps2). In a running yellow the time already elapsed
  // counts against the entry time (unknown elapsed time: none of it is left).
  const double y = options.yellow_entry_decel_mps2 > 0.0 ? speed_mps / (2.0 * options.yellow_entry_decel_mps2) : 0.0;
  if (isYellowState(c0) && !cannot_stop && y > 0.0) {
    const double elapsed = w.exact ? ph0.duration_s - to_switch
                                   : (program.elapsed_known ? program.elapsed_in_phase_s : y);
    const double entry = std::min(std::max(y - elapsed, 0.0), rem_min);
    push(true, entry, entry);
    push(false, rem_min - entry, rem_max - entry);
  } else {
    push(green0, rem_min, rem_max);
  }

  // The following phases until the earliest start passes the horizon. The cap on phases only guards
  // against programs of zero-length phases.
  double earliest = rem_min;
  char c_prev = c0;
  for (int i = 1; i < 100000 && earliest <= options.horizon_s; ++i) {
    const SignalPhase& ph = program.phases[(j0 + i) % n];
    const char c = ph.state[link_index];
    // The yellow right after the running green is judged like the running one (the car may be past the
    // point of stopping when it shows); any other yellow that ends a green is green for its permissive
    // entry time, and red after it.
    const bool g = isGreenState(c) || (isYellowState(c) && i == 1 && isGreenState(c0) && cannot_stop);
    const double mn = w.exact ? ph.duration_s : ph.min_duration_s;
    const double mx = w.exact ? ph.duration_s : ph.max_duration_s;
    if (!g && isYellowState(c) && isGreenState(c_prev) && y > 0.0) {
      const double entry = std::min(y, mn);
      push(true, entry, entry);
      push(false, mn - entry, mx - entry);
    } else {
      push(g, mn, mx);
    }
    c_prev = c;
    earliest += mn;
  }

  // Certain green of block k: [latest start, earliest end).
  double e = 0.0, l = 0.0;
  const double t_end = t_now_s + options.horizon_s;
  for (const Block& b : blocks) {
    if (b.green && l < e + b.min_s) addWindow(w.green, t_now_s + l, t_now_s + e + b.min_s, t_now_s, t_end);
    e += b.min_s;
    l += b.max_s;
    if (e > options.horizon_s) break;
  }
  return w;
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
