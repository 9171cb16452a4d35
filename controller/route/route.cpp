#include "route/route.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eco::route {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

}  // namespace

int Route::stationOf(float d_m) const {
  const int s = static_cast<int>(std::lround(d_m / dd_m));
  return std::clamp(s, 0, stations() - 1);
}

void Route::validate() const {
  const std::string where = "route '" + name + "'";
  if (!(dd_m > 0.0f)) fail(where, "dd_m must be > 0");
  const size_t n = v_max_mps.size();
  if (n < 2) fail(where, "needs at least 2 stations");
  if (v_min_mps.size() != n || grade_rad.size() != n || feature.size() != n || signal_id.size() != n) {
    fail(where,
         "v_min_mps, grade_rad, feature and signal_id must have one entry per station (" + std::to_string(n) + ")");
  }
  for (size_t s = 0; s < n; ++s) {
    if (!(v_max_mps[s] > 0.0f) || v_min_mps[s] < 0.0f || v_min_mps[s] > v_max_mps[s]) {
      fail(where, "station " + std::to_string(s) + ": speed limits need 0 <= v_min <= v_max, v_max > 0");
    }
    if ((feature[s] == Feature::kSignal) != (signal_id[s] >= 0)) {
      fail(where, "station " + std::to_string(s) + ": signal_id set iff the feature is a signal");
    }
  }
}

Route buildRoute(const RouteSpec& spec) {
  const std::string where = "route spec '" + spec.name + "'";
  if (!(spec.dd_m > 0.0f) || !(spec.length_m >= spec.dd_m)) fail(where, "need dd_m > 0 and length_m >= dd_m");
  // Stations are indexed by int; callers bound them far lower (dp::checkRouteWork, the MPC record reader).
  if (!(spec.length_m / spec.dd_m < 1.0e9f)) fail(where, "length_m / dd_m must be below 1e9 stations");
  if (spec.speed.empty() || spec.speed.front().from_m != 0.0f) fail(where, "speed zones must start at 0 m");
  Route r;
  r.name = spec.name;
  r.dd_m = spec.dd_m;
  const int n = static_cast<int>(std::lround(spec.length_m / spec.dd_m)) + 1;
  r.v_max_mps.assign(n, 0.0f);
  r.v_min_mps.assign(n, 0.0f);
  r.grade_rad.assign(n, 0.0f);
  r.feature.assign(n, Feature::kNone);
  r.signal_id.assign(n, -1);
  for (int s = 0; s < n; ++s) {
    const float d = spec.dd_m * static_cast<float>(s);
    for (const SpeedZone& z : spec.speed) {
      if (d >= z.from_m) {
        r.v_max_mps[s] = z.v_max_mps;
        r.v_min_mps[s] = z.v_min_mps;
      }
    }
    // Grade over step s -> s+1 is the grade at its midpoint.
    for (const GradeZone& z : spec.grade) {
      if (d + 0.5f * spec.dd_m >= z.from_m) r.grade_rad[s] = z.grade_rad;
    }
  }
  auto place = [&](float pos_m, Feature f, int id) {
    const int s = r.stationOf(pos_m);
    if (s == 0 || s == n - 1)
      fail(where, "signal/stop sign at " + std::to_string(pos_m) + " m: not strictly inside the route");
    if (r.feature[s] != Feature::kNone) fail(where, "two features at station " + std::to_string(s));
    r.feature[s] = f;
    r.signal_id[s] = id;
  };
  for (const SignalSpec& sig : spec.signals) place(sig.position_m, Feature::kSignal, sig.id);
  for (float pos : spec.stop_signs_m) place(pos, Feature::kStopSign, -1);
  r.validate();
  return r;
}

const SignalForecast* SpatForecast::find(int signal_id) const {
  for (const SignalForecast& s : signals) {
    if (s.signal_id == signal_id) return &s;
  }
  return nullptr;
}

SignalForecast FixedTimeSignal::forecast(double t_now_s, double horizon_s, double dist_m, double v_mps,
                                         double decel_mps2) const {
  SignalForecast out;
  out.signal_id = id;
  const double cyc = cycle_s();
  const double t_end = t_now_s + horizon_s;
  // The car cannot stop before the line: critical braking distance at least the distance left.
  const bool cannot_stop = v_mps * v_mps / (2.0 * decel_mps2) >= dist_m;
  const double first = offset_s + std::floor((t_now_s - offset_s) / cyc) * cyc;  // green start of this cycle
  bool first_cycle = true;
  for (double g0 = first; g0 < t_end; g0 += cyc) {
    const double g1 = g0 + green_s;
    double end = g1;
    // The yellow rule judges only the yellow of the cycle running now (green or yellow showing): a later
    // yellow is red, the car will have had time to stop for it.
    if (first_cycle && t_now_s < g1 + yellow_s && cannot_stop) end = g1 + yellow_s;
    first_cycle = false;
    const double a = std::max(g0, t_now_s);
    const double b = std::min(end, t_end);
    if (b > a) out.green.push_back({a, b});
  }
  return out;
}

int relativeGreenWindows(const SignalForecast& sig, double horizon_end_s, double t_start_s, int max_windows,
                         float* out) {
  for (int i = 0; i < 2 * max_windows; ++i) out[i] = 0.0f;
  int n = 0, dropped = 0;
  for (const GreenWindow& w : sig.green) {
    const double a = std::max(w.start_s, t_start_s);
    const double b = std::min(w.end_s, horizon_end_s);
    if (!(b > a)) continue;
    if (n == max_windows) {
      ++dropped;
      continue;
    }
    out[2 * n] = static_cast<float>(a - t_start_s);
    out[2 * n + 1] = static_cast<float>(b - t_start_s);
    ++n;
  }
  return dropped;
}

}  // namespace eco::route
