#pragma once
// Builds a HorizonProblem from the route, the SPaT forecast and the route DP, and the bench sequence of
// realistic horizon problems (shared by `ecodrive bench`, the tests and the GPU bench/tests).
#include <vector>

#include "dp/horizon_problem.hpp"
#include "dp/route_dp.hpp"
#include "route/route.hpp"

namespace eco::dp {

// Horizon from station `station` at absolute time t_now_s in state x (x.t_rel_s ignored, set to 0):
// n_steps = min(grid.n_steps, last station - station); limits, grades and features of the stations (the
// minimum speed settings.v_min_moving_mps between stop lines); green windows of the forecast relative to
// t_now_s; terminal cost = route value at station + n_steps (the same at every time node). With
// open_beyond_forecast every signal counts as green after the forecast's end (the look-ahead DP's reading:
// what is not known yet is open, as in the route DP), else as red (the horizon's: the safe side). Throws std::invalid_argument when a signal of the
// window is missing from the forecast or the station is the last one. Reuses out's storage.
void buildHorizonProblem(const route::Route& route, int station, double t_now_s, const route::SpatForecast& spat,
                         const RouteValue& terminal, const GridSpec& grid, const DpSettings& settings,
                         const CarState& x, HorizonProblem* out, bool open_beyond_forecast = false);

// Forecast of every signal of the route at time t_now_s for a car at station `station` with speed v_mps
// (yellow rule with settings.yellow_decel_mps2), over grid.tf_s().
route::SpatForecast forecastFixedTime(const route::Route& route, const std::vector<route::FixedTimeSignal>& signals,
                                      int station, double t_now_s, float v_mps, float horizon_s,
                                      const DpSettings& settings);

// The bench corridor: 1.5 km, 50 km/h with a 30 km/h zone, gentle grades, four fixed-time signals with
// different cycles and offsets and one stop sign.
struct BenchScenario {
  route::Route route;
  std::vector<route::FixedTimeSignal> signals;
  float soc_start = 0.0f;  // middle of the SoC window
};
BenchScenario makeBenchScenario(const GridSpec& grid, const model::VehicleParams& vp);

// n horizon problems along the scenario as a car advances: problem i starts at station
// i * (stations - 2) / n at the time and speed of a nominal drive (speed limit cruise, slowing for the stop
// sign), with the SPaT forecast at that time, SoC wandering in the window. Deterministic.
std::vector<HorizonProblem> makeBenchProblems(const BenchScenario& sc, const RouteValue& terminal, const GridSpec& grid,
                                              const DpSettings& settings, int n);

}  // namespace eco::dp
