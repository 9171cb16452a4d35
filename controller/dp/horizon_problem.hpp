#pragma once
// One receding-horizon DP problem (paper eq. 7-9): the grid, the route window of N_H spatial steps, the
// SPaT indicator vectors, the terminal cost and the initial state. Everything a solver reads is here, in
// flat buffers owned by the problem (no globals), so a batch of K problems is K of these and a CUDA
// backend uploads each buffer with one memcpy.
//
// Positions and steps. Position k = 0 .. n_steps sits at distance d_s + k * dd from the horizon start
// d_s (the measured position). Step k = 0 .. n_steps-1 goes from position k to position k+1.
//
// Per-position data (n_steps + 1 entries, index k):
//   v_max_mps[k], v_min_mps[k]  speed limits (eq. 8a). At a stop position v_min does not apply.
// Per-step data (n_steps entries, index k = data of step k and of the position k+1 it ends at):
//   grade_rad[k]                road grade over step k
//   end_feature[k]              route::Feature of position k+1 (0 none, 1 signal, 2 stop sign) as uint8
//   green_windows[k * kGreenWindowFloats + 2 w + {0, 1}]  the green windows [start, end) of the signal at
//                               position k+1 in s relative to t_s (the paper's T_G, eq. 9, as intervals
//                               instead of a sampled indicator): sorted, unused pairs start = end; read only
//                               where end_feature[k] is a signal. Beyond the forecast: red.
// Terminal data:
//   terminal_cost[state]        c_T(v, xi, t) at position n_steps on the state layout of grid.hpp: the
//                               offline full-route DP's value (the same along t), or the look-ahead DP's
//                               cost-to-go there, which prices arriving late or early at the signals beyond
//                               the horizon (mpc/lookahead.hpp). kInfeasibleCost where infeasible.
// Scalars: gamma, acceleration limits, the start station and time t_s, the measured initial state.
//
// n_steps may be below grid.n_steps near the route end (the horizon is cut at the last station).
#include <cstdint>
#include <vector>

#include "dp/grid.hpp"
#include "dp/transition.hpp"

namespace eco::dp {

constexpr int kGreenWindowFloats = 2 * kMaxGreenWindows;

// The defaults of the two settings the DP-MPC exposes as options (mpc/config.hpp's --gamma, --accel-max). The
// DP-MPC calibrates its gamma on the route unless one is given (--gamma auto, dp/time_price.hpp); 0.8 is the
// weight of the bench, the tests and a DpSettings made without one.
inline constexpr double kDefaultGamma = 0.8;
// The baseline's driver (SUMO's default passenger car) accelerates at up to 2.6 m/s^2; at 1.5 the DP could
// not keep the baseline's schedule through mixed's signals (docs/CONTROLLER.md).
inline constexpr double kDefaultAccelMax_mps2 = 2.5;

// The deceleration at which the driver model brakes for a red or a yellow it can still stop at: SUMO's Krauss
// driver at its vType's decel, 4.5 m/s^2 for SUMO's default passenger car, which the built corridors' ego keeps.
inline constexpr double kDriverStopDecel_mps2 = 4.5;

// Weights of the stage cost and comfort limits; not vehicle data, set by the controller configuration.
struct DpSettings {
  // stage cost (gamma * mdot_f + (1 - gamma)) * dt; mdot_f in g/s, dt in s
  float gamma = static_cast<float>(kDefaultGamma);
  float accel_min_mps2 = -2.5f;  // a_min (comfort), eq. 8d
  float accel_max_mps2 = static_cast<float>(kDefaultAccelMax_mps2);  // a_max (comfort)
  float yellow_decel_mps2 = 3.0f;  // deceleration of the yellow rule (critical braking distance)
  // Lowest speed at a station without a stop line: waiting belongs at the line. Below ~4 m/s the DP's
  // cheapest way to lose time is a crawl or a pulse-and-glide between 1.5 and 5.5 m/s in first gear, which
  // the plant pays with converter slip and an engine restart per pulse (docs/CONTROLLER.md).
  float v_min_moving_mps = 4.0f;
  // A car nearer a red stop line than v^2 / (2 b) is braked by its driver model even where the green comes
  // before it would arrive: the DP's crossings of a green still to come start v_lim / (2 b) after its start
  // (v_lim the limit at the line), so that a plan meeting a green's start is not braked short of the line.
  // Urban, no traffic: 327.6 g without, 323.1 g with a lead of 1 s, 319.6 g with v_lim / 9 = 1.54 s
  // (docs/CONTROLLER.md). 0: a green counts from its start.
  float red_check_decel_mps2 = static_cast<float>(kDriverStopDecel_mps2);
};

// A route-long DP's step limits (the route DP, the corridor DP): the settings' weight and comfort limits, the
// default snap fraction; the horizon problem's are stepLimits (solver_common.hpp). Both go through makeStepLimits.
inline StepLimits stepLimitsFor(const DpSettings& s, float grade_rad, float v_min_next_mps, float v_max_next_mps,
                                std::uint8_t end_feature) {
  return makeStepLimits(grade_rad, v_min_next_mps, v_max_next_mps, end_feature, s.gamma, s.accel_min_mps2,
                        s.accel_max_mps2, kSnapFraction);
}

// The measured state of the car (off-grid in general).
struct CarState {
  float v_mps = 0.0f;
  float soc = 0.5f;
  float t_rel_s = 0.0f;  // time since the horizon's start t_s (0 at the measured position)
};

struct HorizonProblem {
  GridSpec grid;           // grid.n_steps is the solver's maximum; n_steps below is this problem's
  int n_steps = 0;         // steps in this horizon (1 .. grid.n_steps)
  int start_station = 0;   // route station of position 0 (for messages and the MPC)
  double t_start_s = 0.0;  // absolute time t_s of position 0

  float gamma = DpSettings{}.gamma;
  float accel_min_mps2 = DpSettings{}.accel_min_mps2;
  float accel_max_mps2 = DpSettings{}.accel_max_mps2;
  float snap_fraction = 1.0e-4f;  // = kSnapFraction; 0.5: nearest-neighbour next states (tests only)

  std::vector<float> v_max_mps;           // n_steps + 1
  std::vector<float> v_min_mps;           // n_steps + 1
  std::vector<float> grade_rad;           // n_steps
  std::vector<std::uint8_t> end_feature;  // n_steps
  std::vector<float> green_windows;       // n_steps * kGreenWindowFloats
  std::vector<float> terminal_cost;       // grid.nStates()

  CarState initial;  // measured state at position 0 (initial.t_rel_s is 0)

  const float* windows(int k) const { return green_windows.data() + static_cast<size_t>(k) * kGreenWindowFloats; }
  // Step k's windows for a candidate: null where position k+1 has no signal.
  const float* signalWindows(int k) const { return end_feature[k] == kEndSignal ? windows(k) : nullptr; }

  // Throws std::invalid_argument naming the field whose size or value is wrong.
  void validate() const;
};

}  // namespace eco::dp
