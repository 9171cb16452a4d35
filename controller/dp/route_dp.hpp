#pragma once
// Offline full-route DP over (v, xi) (paper section III: "an approximate offline solution of a full-route
// optimization under partial information ... used as a terminal cost approximation").
//
//   V_N(v, xi)   = 0 where xi >= soc_target - 0.5 dsoc (SoC neutrality at the route end: xi_N = xi_start
//                  within half a SoC grid step), kPenalty elsewhere (soft: graded by interpolation);
//                  or, with a SoC price lambda > 0 (cost units per unit SoC), lambda (soc_target - xi): linear,
//                  so that it is exact on any SoC grid however coarse (the look-ahead DP's 3 nodes, where a
//                  threshold half a 0.25 step wide would turn every use of the battery into a penalty)
//   V_s(v, xi)   = min_u  c_s(v, u) + V_{s+1}(v_{s+1}, xi_{s+1}),   s = N-1 .. 0
//
// with the same transition functions as the horizon DP (dp/transition.hpp) and the route's speed limits,
// grades and stop signs, but no SPaT and no time state (signals are open: partial information, the car
// may neither stop nor wait there). The horizon starting at station s uses V_{s + n_steps} as its terminal
// cost c_T (constant along t).
//
// Layout: value[station * (n_v * n_soc) + iv * n_soc + isoc], station = 0 .. n_stations-1, on the v and SoC
// axes of the horizon grid. Nodes without any feasible control hold kInfeasibleCost (transition.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "model/vehicle_params.hpp"
#include "route/route.hpp"

namespace eco::dp {

struct RouteValue {
  int n_stations = 0;
  int n_v = 0;
  int n_soc = 0;
  float soc_target = 0.0f;
  std::uint64_t key = 0;     // hash of route, grid axes, vehicle and settings (the cache key)
  std::vector<float> value;  // n_stations * n_v * n_soc

  const float* at(int station) const { return value.data() + static_cast<size_t>(station) * n_v * n_soc; }
};

// Solves the route DP (OpenMP over v). Prints a progress line to stderr when it runs over a second.
RouteValue solveRouteDp(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                        const DpSettings& settings, float soc_target, float soc_price = 0.0f);

// The price of one unit of SoC in stage-cost units: gamma x the fuel that would have stored it (pack energy
// at the OCV of soc / (LHV x the plant's SoC-correction efficiency)), the SoC-corrected fuel's own rate.
float socPrice(const model::VehicleParams& vp, const DpSettings& settings, float soc, float correction_efficiency);

// The cache key: FNV-1a 64 over the route arrays, the grid's v/SoC/control axes and dd, the vehicle bytes,
// the settings and soc_target.
std::uint64_t routeDpKey(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                         const DpSettings& settings, float soc_target, float soc_price = 0.0f);

// $ECO_CACHE_DIR, else $XDG_CACHE_HOME/ecodrive, else $HOME/.cache/ecodrive, else ./ecodrive-cache.
std::string defaultCacheDir();

// Loads <cache_dir>/route_dp_<key hex>.bin when present and valid, else solves and writes it (creating the
// directory). cache_dir empty = defaultCacheDir(). A failed write is reported on stderr, not fatal.
RouteValue loadOrSolveRouteDp(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                              const DpSettings& settings, float soc_target, const std::string& cache_dir = "",
                              float soc_price = 0.0f);

}  // namespace eco::dp
