#pragma once
// The corridor DP: a time-dependent DP over the whole remaining route, J(s, v, t), with every signal's
// green windows in absolute time. The paper's terminal cost (route_dp.hpp) has no time state, so a horizon
// 200 m long cannot know that arriving 13 s later at a stop sign costs a full red two signals further on
// (docs/CONTROLLER.md: urban's TL12 behind STOP2). Fixed-time programs are known to the second
// for the whole trip, so their cost can be priced where it is decided: the horizon's terminal cost becomes
//
//   c_T(v, xi, t) = V_route(v, xi) + [J(s_end, v, t) - V_open(s_end, v)]
//
// where the bracket is what the signals beyond the horizon add to the cost-to-go when arriving at s_end at
// time t, and V_open is the same DP with every signal open (the route DP's partial information). The route
// DP on the horizon's fine SoC axis keeps pricing the SoC.
//
// The state has no SoC: the battery is priced linearly at the SoC-corrected fuel's rate (dp::socPrice) at
// one nominal SoC, so each transition's cost depends on (s, v, control) only, not on t. The transitions
// are the horizon DP's (evalTransition: model, torque and acceleration limits, speed limits, stop signs,
// the minimum speed between stop lines), on a coarse grid (1 m/s, 12 x 3 torques). A car may stop at a
// signal's line and leave at the start of its next green (the time jump); a crossing is tested at its
// continuous arrival time. Beyond a signal's known_until_s it counts as open (an actuated signal's later
// greens are not known: they must not make the value infeasible).
//
// Time axis: absolute t = t_origin + it * dt (the horizon grid's time step), from the solve's time to the
// earliest possible arrival at the route's end plus span_s (J at the end: the lateness beyond a deadline,
// else 0). Layout: value[(s - first_station) * n_v * n_t +
// iv * n_t + it].
//
// Where the recursion runs: on the CPU's cores (one OpenMP team over the stations, Highway time rows), or where
// setRelax says (dp/corridor_relax.hpp: the CUDA backend's device, one kernel per station); both evaluate the
// node arithmetic of dp/corridor_cell.hpp and give the same table to the bit.
#include <vector>

#include <memory>

#include "dp/corridor_relax.hpp"
#include "dp/grid.hpp"
#include "dp/horizon_problem.hpp"
#include "model/vehicle_params.hpp"
#include "route/route.hpp"

namespace eco::dp {

struct CorridorOptions {
  float dv_mps = 1.0f;              // speed step over the horizon grid's range
  int n_te = 23, n_tb = 3;          // torque nodes over the horizon grid's ranges (12: no start from rest within a_max)
  float span_s = 900.0f;            // time axis beyond the earliest possible arrival at the route's end
  float green_end_margin_s = 0.0f;  // each green window ends this much earlier for this DP (aim inside it)
  float soc_nominal = 0.5f;         // SoC of the battery current and of the SoC price
  float soc_correction_efficiency = 0.30f;  // the plant's [accounting] value (dp::socPrice)
  // The price of each second of arrival at the route's end after the solve's deadline, stage-cost units: at
  // gamma 0.8, 10 is 12.5 g/s, far above what a second saved costs in fuel at the limits, so the budget is
  // kept wherever the limits and the signals allow (1, 1.25 g/s, let mixed run 40 s over: docs/CONTROLLER.md).
  float late_cost_per_s = 10.0f;
};

// solve()'s deadline when the trip has none.
constexpr double kNoDeadline_s = 1.0e30;
// solve()'s reference arrival when the trip has none (no second is free).
constexpr double kNoReference_s = -1.0e30;

// The value of arriving at the route's end at absolute time t_s: late_cost_per_s a second past
// arrival_deadline_s, and (1 - gamma) a second before reference_arrival_s (a second saved before the reference
// trip's arrival is worth nothing). The corridor DP's end value, and the oracle's, so that both price the trip alike.
float tripEndCost(double t_s, double arrival_deadline_s, double reference_arrival_s, float late_cost_per_s,
                  float gamma);

// One signal's green windows, absolute time, sorted [start, end); open from known_until_s on.
struct CorridorSignal {
  int signal_id = -1;
  std::vector<route::GreenWindow> green;
  double known_until_s = 0.0;
};

// The windows of every signal of a forecast, known until the forecast's end.
std::vector<CorridorSignal> corridorSignals(const route::SpatForecast& spat);

class CorridorDp {
 public:
  // Throws std::invalid_argument when the options do not fit (dv, torque nodes, span).
  CorridorDp(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
             const DpSettings& settings, const CorridorOptions& opt);

  // Solves J for stations station .. last from absolute time t_s on. Every signal of the route at or beyond
  // station + 1 must be in signals (std::invalid_argument otherwise, naming it). Arriving at the route's end
  // after arrival_deadline_s (absolute) costs late_cost_per_s a second: the trip's time budget, met where
  // the fuel it takes is worth it at that price. Arriving before reference_arrival_s (absolute) costs the
  // stage's time price, (1 - gamma) a second, up to it: a second saved before the reference trip's arrival
  // (dp/reference_trip.hpp) is worth nothing, so the plan spends it on fuel.
  void solve(int station, double t_s, const std::vector<CorridorSignal>& signals,
             double arrival_deadline_s = kNoDeadline_s, double reference_arrival_s = kNoReference_s);
  // Solves the recursion with relax from now on (dp/corridor_relax.hpp: the GPU's; it gets the timed steps at
  // once), nullptr: on the CPU's cores. Throws what relax->setSteps throws.
  void setRelax(std::unique_ptr<CorridorRelax> relax);
  bool solved() const { return first_station_ >= 0; }
  double tEnd_s() const { return t_origin_s_ + grid_.dt_grid_s * (grid_.n_t - 1); }
  double lastSolveMs() const { return solve_ms_; }

  // J(station, v, t), interpolated on (v, t); kInfeasibleCost outside the solved range or where infeasible.
  float value(int station, float v_mps, double t_s) const;
  // V_open(station, v): the same DP with every signal open (no time state).
  float openValue(int station, float v_mps) const;
  // The time V_open's own trip takes from (station, v) to the route's end: the time of each node's best control
  // added up along the recursion, interpolated as V_open is; NaN where V_open is infeasible.
  double openPlanTime_s(int station, float v_mps) const;
  // Adds J(s_end, v, t_start + t) - V_open(s_end, v) to h->terminal_cost at every (v, xi, t) node (the
  // horizon's own grid); a large finite cost where J is infeasible, kInfeasibleCost where V_open is.
  // Requires solved() and s_end within.
  void addToTerminal(HorizonProblem* h) const;

  // The corridor DP's own plan from (station, v, t): at each station the control that minimises its cost plus
  // J at the next state, on the continuous state (the car it would drive, for diagnostics and tests).
  struct PlanPoint {
    int station;
    double t_s;     // on arrival (before any wait)
    float v_mps;
    double wait_s;  // stood at this station's signal
    double cost;    // cumulative stage cost
  };
  std::vector<PlanPoint> plan(int station, float v_mps, double t_s) const;

  const GridSpec& grid() const { return grid_; }
  // J at every node of the last solve, stations firstStation() .. last in the layout above (tableFloats() values),
  // for tests and diagnostics; nullptr while unsolved.
  const float* table() const;
  size_t tableFloats() const;
  int firstStation() const { return first_station_; }

 private:
  using Step = CorridorStep;
  // The plan's move from station s at (v, leaving at t_go_s) under control c, on the continuous state.
  struct Move {
    bool feasible = false;
    bool inside = false;  // every node the next state's value reads is feasible (insideFeasibleNodes)
    double arrival_s = 0.0, wait_s = 0.0;
    float v_next_mps = 0.0f;
    double next_value = 0.0, cost = 0.0;  // J at the next state; stage (and wait) cost plus it
  };
  Move moveFrom(int s, float v_mps, double t_go_s, int c) const;
  // Where value() reads at (station, v, t): J's layer of the station (nullptr outside the solved stations or
  // the time axis) and the speed and time positions on it.
  struct Cell {
    const float* j;
    AxisPos v, t;
  };
  Cell cellAt(int station, float v_mps, double t_s) const;
  float valueIn(const Cell& cell) const;             // value() at that cell
  bool insideFeasibleNodes(const Cell& cell) const;  // every node value() reads there is feasible
  // The transition of step s -> s+1 from speed v with control c (timed: signals as stop lines), on a time
  // axis without end (insideTimeAxis bounds it).
  Step stepFrom(int s, bool open, float v_mps, int c) const;
  void buildSteps(int s, bool open, std::vector<Step>* out) const;
  // Appends the feasible ones of all (speed node by node, controls ascending) to *steps; begin[iv]: the first of
  // node iv's, begin[n_v]: the end.
  void feasibleSteps(const std::vector<Step>& all, int* begin, std::vector<Step>* steps) const;
  void buildOpenValue();  // timed_ and open_ (the constructor's work)
  // The time axis from station on (grid_.n_t) and the signals' windows relative to t_s (windows_).
  void setTimeAxis(int station);
  void gatherWindows(int station, double t_s, const std::vector<CorridorSignal>& signals);
  // J at the route's end: the lateness past the deadline, the time before the reference arrival
  void fillEndValue(double t_s, double arrival_deadline_s, double reference_arrival_s, float* j_end) const;
  void relaxStation(int s, const std::vector<route::GreenWindow>& win, const float* jn, float* jh) const;
  bool insideTimeAxis(const Step& st) const;  // its arrival on this solve's time axis (axisPos' `inside`)
  float waitAt(float wait_s) const;  // cost of standing wait_s at a line (time, restart, auxiliary load)

  const route::Route& route_;
  GridSpec grid_;  // coarse v and torque axes; n_t set by solve()
  model::VehicleParams vp_;
  DpSettings settings_;
  CorridorOptions opt_;
  float soc_price_ = 0.0f;
  int first_station_ = -1;
  double t_origin_s_ = 0.0;
  double solve_ms_ = 0.0;
  std::vector<float> value_;     // J (layout above) when solved on the CPU's cores
  std::vector<float> open_;      // V_open: value_ layout without t, for every station of the route
  std::vector<float> open_time_;  // the time of V_open's policy to the route's end, same layout
  CorridorSteps timed_;  // per station 0 .. last - 1: the timed steps to the next, and the wait's price
  std::vector<std::vector<route::GreenWindow>> windows_;  // per station from first_station_: relative, as solved
  std::unique_ptr<CorridorRelax> relax_;  // where the recursion runs; null: the CPU's cores
  const float* relax_table_ = nullptr;    // relax_'s table of the last solve (owned by relax_)
  std::vector<float> j_end_;              // J at the route's end, handed to relax_
};

}  // namespace eco::dp
