#pragma once
// Route and signal-timing types seen by the DP controller.
//
// A Route is the ego's corridor, indexed by distance along it and sampled at the DP's spatial step
// dd (paper: d_{s+1} = d_s + dd, dd = 10 m). Station s sits at distance s * dd from the route start;
// every distance-based feature (speed limits, grade, signal stop lines, stop signs) is attached to the
// station nearest to it. The DP, the offline full-route DP and the MPC only ever read stations.
//
// A SpatForecast is the signal phase and timing (SPaT) the car knows at one instant: for each signal
// ahead, its green windows over the next t_f seconds in absolute simulation time. The paper's yellow
// rule (yellow counts as green only when the car can no longer stop before the line, else as red) is
// applied by whoever builds the forecast (FixedTimeSignal::forecast here, the SUMO bridge in cosim/);
// the DP sees green/red only.
//
// relativeGreenWindows() turns a forecast into what the DP reads: the green windows relative to a horizon's
// start time (the paper's indicator vector I_G, eq. 9, kept as intervals instead of samples).
#include <cstdint>
#include <string>
#include <vector>

namespace eco::route {

// What sits at a station. A station holds at most one of them (the builder rejects two).
enum class Feature : std::uint8_t { kNone = 0, kSignal = 1, kStopSign = 2 };

struct Route {
  float dd_m = 10.0f;            // station spacing (the DP's spatial step), m
  std::vector<float> v_max_mps;  // speed limit at each station (size n_stations)
  std::vector<float> v_min_mps;  // minimum speed at each station (0 where none; ignored at stops)
  std::vector<float> grade_rad;  // road grade from station s to s+1 (uphill > 0); size n_stations
  std::vector<Feature> feature;  // feature at each station
  std::vector<int> signal_id;    // id of the signal at each station, -1 where none
  std::string name;              // for messages and cache keys

  int stations() const { return static_cast<int>(v_max_mps.size()); }
  float length_m() const { return dd_m * static_cast<float>(stations() - 1); }
  // Station index of distance d_m (rounded to nearest).
  int stationOf(float d_m) const;
  // Throws std::invalid_argument naming the field when sizes disagree or values are out of range.
  void validate() const;
};

// Route features given by distance, turned into a Route by buildRoute().
struct SpeedZone {
  float from_m;  // zone starts here (inclusive) and lasts until the next zone
  float v_max_mps;
  float v_min_mps;
};
struct GradeZone {
  float from_m;
  float grade_rad;
};
struct SignalSpec {
  int id;
  float position_m;  // stop line
};
struct RouteSpec {
  std::string name;
  float length_m = 0.0f;
  float dd_m = 10.0f;
  std::vector<SpeedZone> speed;  // sorted by from_m, the first at 0
  std::vector<GradeZone> grade;  // sorted by from_m; none = flat
  std::vector<SignalSpec> signals;
  std::vector<float> stop_signs_m;  // stop-sign positions
};
Route buildRoute(const RouteSpec& spec);

// Green windows of one signal, absolute simulation time, sorted, non-overlapping, [start, end).
struct GreenWindow {
  double start_s;
  double end_s;
};
struct SignalForecast {
  int signal_id;
  std::vector<GreenWindow> green;
};
struct SpatForecast {
  double t_now_s = 0.0;     // time the forecast was made
  double horizon_s = 80.0;  // windows are known over [t_now_s, t_now_s + horizon_s]; beyond: red
  std::vector<SignalForecast> signals;
  // Null when the signal is not in the forecast (the caller treats it as an error).
  const SignalForecast* find(int signal_id) const;
};

// A fixed-time signal program: cycle of green, yellow and red (in that order), shifted by offset_s
// (the cycle's green starts at offset_s + n * cycle_s).
struct FixedTimeSignal {
  int id = 0;
  double offset_s = 0.0;
  double green_s = 30.0;
  double yellow_s = 3.0;
  double red_s = 30.0;

  double cycle_s() const { return green_s + yellow_s + red_s; }
  // Green windows over [t_now_s, t_now_s + horizon_s] with the paper's yellow rule: a yellow interval
  // counts as green when the car, at distance dist_m from the stop line and speed v_mps, cannot stop
  // before the line at the comfortable deceleration decel_mps2 (critical braking distance
  // v^2 / (2 decel) >= dist_m), and as red otherwise. Only the yellow of the cycle running now (green or
  // yellow showing) is judged this way: later yellows are red (the car will have had time to stop).
  SignalForecast forecast(double t_now_s, double horizon_s, double dist_m, double v_mps, double decel_mps2) const;
};

// The first max_windows green windows of sig that overlap [t_start_s, horizon_end_s], clipped to it, relative
// to t_start_s, as pairs out[2 w] = start, out[2 w + 1] = end; unused pairs are (0, 0) (never green). A
// window cut by horizon_end_s ends there (beyond the forecast: red). Returns the number of windows dropped
// because max_windows were full (they count as red: the conservative side).
int relativeGreenWindows(const SignalForecast& sig, double horizon_end_s, double t_start_s, int max_windows,
                         float* out);

}  // namespace eco::route
