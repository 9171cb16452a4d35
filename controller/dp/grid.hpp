#pragma once
// The DP grids (paper section III/IV): states speed v, state of charge xi, travel time t; controls
// engine torque command T_eng and BSG torque T_bsg; the spatial step dd and the horizon length N_H.
//
// All axes are uniform:
//   v_i    = v0_mps   + i * dv_mps,    i = 0 .. n_v - 1      (v0_mps = 0: the stopped car is node 0)
//   xi_j   = soc0     + j * dsoc,      j = 0 .. n_soc - 1    (the SoC window [soc0, soc0+(n_soc-1) dsoc])
//   t_l    = l * dt_grid_s,            l = 0 .. n_t - 1      relative to the horizon's start time t_s;
//                                                            dt_grid_s = t_f / n_t (paper: 80 s / 40 = 2 s)
//   Te_e   = t_eng0_nm + e * dt_eng_nm, e = 0 .. n_te - 1    (below the closed-throttle torque: fuel cut +
//                                                            friction brakes, see model/spatial_step.hpp)
//   Tb_b   = t_bsg0_nm + b * dt_bsg_nm, b = 0 .. n_tb - 1    (< 0 generating, > 0 motoring)
//
// Table layouts used by every backend (CPU and CUDA alike):
//   state index   = ((iv * n_soc) + isoc) * n_t + it       (time innermost: a SIMD lane / warp walks t)
//   control index = ie * n_tb + ib                          (the order controls are tried in; ties go to
//                                                            the lowest control index)
//   (v, control)  = iv * n_controls + control               (the per-step transition table, kernel 1)
//   (v, xi)       = iv * n_soc + isoc                       (terminal cost, offline route DP)
//
// GridSpec is trivially copyable (copy it to the device as bytes); makeGrid() fills the ranges.
#include <cstdint>
#include <string>
#include <type_traits>

#include "model/hd.hpp"
#include "model/vehicle_params.hpp"

namespace eco::dp {

struct GridSpec {
  // --- sizes ---
  int n_v = 0, n_soc = 0, n_t = 0, n_te = 0, n_tb = 0;
  int n_steps = 0;  // N_H, spatial steps per horizon (paper: 20)
  // --- axes ---
  float v0_mps = 0.0f, dv_mps = 0.0f;
  float soc0 = 0.0f, dsoc = 0.0f;
  float dt_grid_s = 0.0f;  // time-grid step = t_f / n_t
  float t_eng0_nm = 0.0f, dt_eng_nm = 0.0f;
  float t_bsg0_nm = 0.0f, dt_bsg_nm = 0.0f;
  float dd_m = 0.0f;  // spatial step (paper: 10 m)

  ECO_HD int nControls() const { return n_te * n_tb; }
  ECO_HD int nStates() const { return n_v * n_soc * n_t; }
  ECO_HD int nVSoc() const { return n_v * n_soc; }
  ECO_HD int stateIndex(int iv, int isoc, int it) const { return (iv * n_soc + isoc) * n_t + it; }
  ECO_HD float v(int iv) const { return v0_mps + dv_mps * static_cast<float>(iv); }
  ECO_HD float soc(int isoc) const { return soc0 + dsoc * static_cast<float>(isoc); }
  ECO_HD float t(int it) const { return dt_grid_s * static_cast<float>(it); }
  ECO_HD float tEng(int ie) const { return t_eng0_nm + dt_eng_nm * static_cast<float>(ie); }
  ECO_HD float tBsg(int ib) const { return t_bsg0_nm + dt_bsg_nm * static_cast<float>(ib); }
  ECO_HD float vMax() const { return v(n_v - 1); }
  ECO_HD float socMax() const { return soc(n_soc - 1); }
  float tf_s() const { return dt_grid_s * static_cast<float>(n_t); }
};
static_assert(std::is_trivially_copyable<GridSpec>::value, "GridSpec is copied to the device as bytes");

// Sizes and the ranges that are not vehicle data. The torque and SoC ranges come from the vehicle.
struct GridSizes {
  int n_v, n_soc, n_t, n_te, n_tb;
};
constexpr GridSizes kPaperSizes{35, 26, 40, 23, 30};  // the paper's (n_x1, n_x2, n_x3, n_u1, n_u2)
constexpr GridSizes kCoarseSizes{14, 6, 20, 11, 5};   // for fast tests (t_f kept at 80 s -> 4 s step)

struct GridOptions {
  GridSizes sizes = kPaperSizes;
  int n_steps = 20;         // N_H (paper: 20 steps = 200 m)
  float dd_m = 10.0f;       // spatial step
  float tf_s = 80.0f;       // t_f, maximum travel time over the horizon
  float v_max_mps = 20.0f;  // top of the speed grid (>= every speed limit of the routes driven)
  // Braking capability at the crank expressed as the lowest engine torque command: the friction brakes
  // give T_brake = T_cmd - T_closed_throttle (see spatialStep). Negative, N m.
  float t_eng_min_nm = -400.0f;  // ~ -2.5 m/s^2 at 14 m/s in 5th gear for the 1.8 t car
};

// Grid from the options: v on [0, v_max_mps]; SoC on the vehicle's window [soc_min, soc_max]; T_eng on
// [t_eng_min_nm, max of the engine's full-load curve]; T_bsg on [min of the generating limit, max of the
// motoring limit]; dt_grid_s = tf_s / n_t. Throws std::invalid_argument naming the bad field.
GridSpec makeGrid(const GridOptions& opt, const model::VehicleParams& vp);

// "paper", "coarse" or "NV,NSOC,NT,NTE,NTB" -> sizes. Throws std::invalid_argument with the text.
GridSizes parseGridSizes(const std::string& text);
std::string describe(const GridSpec& g);  // one line: sizes, steps and ranges

}  // namespace eco::dp
