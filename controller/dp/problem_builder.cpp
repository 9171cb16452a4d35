#include "dp/problem_builder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/transition.hpp"

namespace eco::dp {

namespace {

constexpr float kOpenEnd_s = 1.0e6f;  // "green from here on": beyond any time axis

// Appends "green from the forecast's end on" to windows w (kMaxGreenWindows - 1 in use at most), merging
// with a window that runs up to that end.
void openBeyond(float forecast_end_s, float* w) {
  int n = 0;
  while (n < kMaxGreenWindows && w[2 * n] < w[2 * n + 1]) ++n;
  if (n > 0 && w[2 * n - 1] >= forecast_end_s - 1e-3f) {
    w[2 * n - 1] = kOpenEnd_s;
    return;
  }
  w[2 * n] = forecast_end_s;
  w[2 * n + 1] = kOpenEnd_s;
}

// Stopping at the line is always a candidate: a car standing at a signal whose light is not green at the
// time axis' last node may leave at that node (the next green, as far as this horizon can tell, is there or
// later), so the stop candidate stays feasible with a wait of all the axis it has left; the real wait may be
// longer, which the next horizons see. As a crossing it adds only an arrival at exactly the last node (a
// move arriving later is past the axis), which no plan reaches but one that takes the whole axis to get
// there. Windows that start after the last node say nothing more and are replaced.
void departAtAxisEnd(const GridSpec& grid, float* w) {
  const float last_s = grid.t(grid.n_t - 1);
  int n = 0;
  while (n < kMaxGreenWindows && w[2 * n] < w[2 * n + 1] && w[2 * n] <= last_s) ++n;
  if (n > 0 && w[2 * n - 1] > last_s) return;  // green at the last node
  if (n == kMaxGreenWindows) --n;               // all slots in use before it: the last gives way
  for (int i = 2 * n; i < kGreenWindowFloats; ++i) w[i] = 0.0f;
  w[2 * n] = last_s;
  w[2 * n + 1] = kOpenEnd_s;
}

// Each green window of w still to come starts lead_s later (DpSettings::red_check_decel_mps2); one too short
// for that is left as it is (a departure-only window).
void delayComingGreens(float lead_s, float* w) {
  for (int i = 0; i < kMaxGreenWindows && w[2 * i] < w[2 * i + 1]; ++i) {
    if (w[2 * i] > 0.0f && w[2 * i + 1] - w[2 * i] > 2.0f * lead_s) w[2 * i] += lead_s;
  }
}

}  // namespace

void buildHorizonProblem(const route::Route& route, int station, double t_now_s, const route::SpatForecast& spat,
                         const RouteValue& terminal, const GridSpec& grid, const DpSettings& settings,
                         const CarState& x, HorizonProblem* out, bool open_beyond_forecast) {
  const int last = route.stations() - 1;
  if (station < 0 || station >= last) {
    throw std::invalid_argument("buildHorizonProblem: station " + std::to_string(station) + " outside 0 .. " +
                                std::to_string(last - 1) + " of route '" + route.name + "'");
  }
  if (terminal.n_stations != route.stations() || terminal.n_v != grid.n_v || terminal.n_soc != grid.n_soc) {
    throw std::invalid_argument("buildHorizonProblem: route value does not match route '" + route.name + "' / grid");
  }
  HorizonProblem& p = *out;
  const int n = std::min(grid.n_steps, last - station);
  p.grid = grid;
  p.n_steps = n;
  p.start_station = station;
  p.t_start_s = t_now_s;
  p.gamma = settings.gamma;
  p.accel_min_mps2 = settings.accel_min_mps2;
  p.accel_max_mps2 = settings.accel_max_mps2;
  p.v_max_mps.resize(n + 1);
  p.v_min_mps.resize(n + 1);
  p.grade_rad.resize(n);
  p.end_feature.resize(n);
  p.green_windows.assign(static_cast<size_t>(n) * kGreenWindowFloats, 0.0f);
  for (int k = 0; k <= n; ++k) {
    const int s = station + k;
    p.v_max_mps[k] = route.v_max_mps[s];
    // Between stop lines the car keeps moving: waiting belongs at the line (the time jump), not in a crawl.
    const bool stop_line = route.feature[s] != route::Feature::kNone;
    p.v_min_mps[k] = stop_line || k == 0 ? route.v_min_mps[s] : std::max(route.v_min_mps[s], settings.v_min_moving_mps);
  }
  for (int k = 0; k < n; ++k) {
    const int s = station + k + 1;
    p.grade_rad[k] = route.grade_rad[station + k];
    p.end_feature[k] = static_cast<std::uint8_t>(route.feature[s]);
    if (route.feature[s] == route::Feature::kSignal) {
      const route::SignalForecast* f = spat.find(route.signal_id[s]);
      if (!f) {
        throw std::invalid_argument("buildHorizonProblem: signal " + std::to_string(route.signal_id[s]) +
                                    " at station " + std::to_string(s) + " is missing from the SPaT forecast");
      }
      const double end_s = spat.t_now_s + spat.horizon_s;
      float* w = p.green_windows.data() + static_cast<size_t>(k) * kGreenWindowFloats;
      route::relativeGreenWindows(*f, end_s, t_now_s, kMaxGreenWindows - (open_beyond_forecast ? 1 : 0), w);
      if (settings.red_check_decel_mps2 > 0.0f) {
        delayComingGreens(route.v_max_mps[s] / (2.0f * settings.red_check_decel_mps2), w);
      }
      if (open_beyond_forecast) openBeyond(static_cast<float>(end_s - t_now_s), w);
      departAtAxisEnd(grid, w);
    }
  }
  const float* tc = terminal.at(station + n);
  p.terminal_cost.resize(grid.nStates());
  for (int pair = 0; pair < grid.nVSoc(); ++pair) {
    std::fill_n(p.terminal_cost.begin() + static_cast<std::ptrdiff_t>(pair) * grid.n_t, grid.n_t, tc[pair]);
  }
  p.initial = x;
  p.initial.t_rel_s = 0.0f;
}

route::SpatForecast forecastFixedTime(const route::Route& route, const std::vector<route::FixedTimeSignal>& signals,
                                      int station, double t_now_s, float v_mps, float horizon_s,
                                      const DpSettings& settings) {
  route::SpatForecast f;
  f.t_now_s = t_now_s;
  f.horizon_s = horizon_s;
  for (const route::FixedTimeSignal& sig : signals) {
    int at = -1;
    for (int s = 0; s < route.stations(); ++s) {
      if (route.signal_id[s] == sig.id) at = s;
    }
    if (at < 0) throw std::invalid_argument("forecastFixedTime: signal " + std::to_string(sig.id) + " not on route");
    const double dist_m = route.dd_m * (at - station);
    if (dist_m < 0.0) continue;  // behind the car
    f.signals.push_back(sig.forecast(t_now_s, horizon_s, dist_m, v_mps, settings.yellow_decel_mps2));
  }
  return f;
}

BenchScenario makeBenchScenario(const GridSpec& grid, const model::VehicleParams& vp) {
  route::RouteSpec spec;
  spec.name = "bench-corridor";
  spec.length_m = 1500.0f;
  spec.dd_m = grid.dd_m;
  const float kmh = 1.0f / 3.6f;
  spec.speed = {{0.0f, 50.0f * kmh, 0.0f}, {600.0f, 30.0f * kmh, 0.0f}, {900.0f, 50.0f * kmh, 0.0f}};
  spec.grade = {{0.0f, 0.0f}, {300.0f, 0.02f}, {700.0f, -0.015f}, {1100.0f, 0.0f}};
  spec.signals = {{1, 250.0f}, {2, 520.0f}, {3, 1000.0f}, {4, 1320.0f}};
  spec.stop_signs_m = {780.0f};
  BenchScenario sc;
  sc.route = route::buildRoute(spec);
  sc.signals = {
      {1, 0.0, 30.0, 3.0, 27.0}, {2, 10.0, 25.0, 3.0, 32.0}, {3, 20.0, 35.0, 4.0, 31.0}, {4, 5.0, 20.0, 3.0, 37.0}};
  sc.soc_start = 0.5f * (vp.soc_min + vp.soc_max);
  return sc;
}

std::vector<HorizonProblem> makeBenchProblems(const BenchScenario& sc, const RouteValue& terminal, const GridSpec& grid,
                                              const DpSettings& settings, int n) {
  const route::Route& r = sc.route;
  const int last = r.stations() - 1;
  // Nominal drive: speed limit, ramps of 1 m/s^2 out of the start and into and out of the stop sign.
  int stop_station = -1;
  for (int s = 0; s < r.stations(); ++s) {
    if (r.feature[s] == route::Feature::kStopSign) stop_station = s;
  }
  const float a_nom = 1.0f;
  std::vector<float> v(r.stations());
  std::vector<double> t(r.stations(), 0.0);
  for (int s = 0; s < r.stations(); ++s) {
    float vs = std::min(r.v_max_mps[s], grid.vMax());
    vs = std::min(vs, std::sqrt(2.0f * a_nom * r.dd_m * s));
    if (stop_station >= 0) vs = std::min(vs, std::sqrt(2.0f * a_nom * r.dd_m * std::abs(s - stop_station)));
    v[s] = vs;
    if (s > 0) t[s] = t[s - 1] + r.dd_m / std::max(0.5f * (v[s] + v[s - 1]), 0.5f);
  }
  std::vector<HorizonProblem> out(n);
  for (int i = 0; i < n; ++i) {
    const int s = static_cast<int>(static_cast<long long>(i) * (last - 1) / std::max(n - 1, 1));
    CarState x;
    x.v_mps = v[s];
    x.soc = sc.soc_start + 0.03f * std::sin(0.7f * static_cast<float>(i));  // SoC wanders in the window
    const route::SpatForecast f = forecastFixedTime(r, sc.signals, s, t[s], x.v_mps, grid.tf_s(), settings);
    buildHorizonProblem(r, s, t[s], f, terminal, grid, settings, x, &out[i]);
  }
  return out;
}

}  // namespace eco::dp
