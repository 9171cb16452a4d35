#pragma once
// The look-ahead DP: the inner horizon (paper: 200 m, 80 s) sees at most one or two signals, so on its own
// it cannot slow down early for a red 400 m ahead, nor keep the phase of a green wave. The paper's terminal
// cost, the offline route DP over (v, xi), has no time state and so no signals at all. The look-ahead DP is
// the same horizon problem (dp/horizon_problem.hpp, the same solvers and model) on a coarse grid over a
// longer window (default 800 m and 180 s), solved from the same station, time and state at every MPC step
// with the same SPaT forecast; its cost-to-go at the inner horizon's last position, interpolated onto the
// inner speed nodes at the measured SoC, adds its time-dependent part to the inner terminal cost (the route
// DP's value on the inner grid, which keeps pricing the SoC): lookahead.cpp. Its own terminal is the route
// DP on its grid. Both share the time axis node for node (the same time step), so no interpolation in t.
// Beyond the forecast the look-ahead counts every signal as green (open, as the route DP does): what is not
// known yet must not make the terminal cost infeasible.
#include <memory>
#include <string>

#include "dp/dp_solver.hpp"
#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "dp/route_dp.hpp"
#include "route/route.hpp"

namespace eco::mpc {

struct LookaheadOptions {
  int n_steps = 80;         // spatial steps of the look-ahead window (at the horizon's dd)
  float tf_s = 240.0f;      // its time axis (a multiple of the horizon grid's time step)
  float dv_mps = 1.0f;      // speed step of its grid (over the horizon grid's speed range)
  int n_soc = 3, n_te = 12, n_tb = 3;
  float soc_target = 0.5f;  // the route DP's SoC neutrality target
  // The plant's [accounting] soc_correction_efficiency: with it the look-ahead's route DP prices SoC linearly at
  // the SoC-corrected fuel's rate (dp::socPrice), which a 3-node SoC axis represents exactly.
  float soc_correction_efficiency = 0.30f;
  std::string cache_dir;    // route-DP cache ("" = default)
};

class Lookahead {
 public:
  // Builds its grid from the horizon grid (same dd, time step, speed and SoC range) and loads or solves its
  // route DP. Throws std::invalid_argument when the options do not fit the horizon grid.
  Lookahead(const route::Route& route, const dp::GridSpec& horizon_grid, const model::VehicleParams& vp,
            const dp::DpSettings& settings, dp::Backend backend, const LookaheadOptions& opt);

  // Solves the look-ahead problem from (station, t_s, x) with forecast spat (covering forecast_s()) and adds
  // its time-dependent part to horizon->terminal_cost (built by buildHorizonProblem for the same station).
  void setTerminal(int station, double t_s, const route::SpatForecast& spat, const dp::CarState& x,
                   dp::HorizonProblem* horizon);

  float tf_s() const { return grid_.tf_s(); }
  // The SPaT span it reads: its time axis but the last kOpenTail_s, where every signal counts as open (a
  // wait for a green the forecast does not show yet, e.g. of an actuated signal, stays feasible at its cost).
  float forecast_s() const { return grid_.tf_s() - kOpenTail_s; }
  static constexpr float kOpenTail_s = 60.0f;
  const dp::GridSpec& grid() const { return grid_; }

 private:
  const route::Route& route_;
  dp::GridSpec grid_;
  model::VehicleParams vp_;
  dp::DpSettings settings_;
  dp::RouteValue terminal_;
  std::unique_ptr<dp::DpSolver> solver_;
  dp::HorizonProblem problem_;
  dp::Policy policy_;
};

}  // namespace eco::mpc
