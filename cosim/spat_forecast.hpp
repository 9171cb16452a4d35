#pragma once
// SPaT forecast: from a signal's live program (what SUMO holds now) to its green windows over the next t_f
// seconds, as the DP needs them (eco::route::SpatForecast, controller/route/route.hpp).
//
// Fixed-time programs: exact. The current phase ends at SUMO's next switch; the following phases follow
// in program order with their durations.
//
// Actuated programs: conservative, "green only where green is certain". Phases are grouped into blocks of
// equal colour for the ego's link (consecutive green phases form one green block, and so on). Block k
// starts at some time in [E_k, L_k] and lasts between m_k and M_k seconds (sums of the phases' min and max
// durations), so E_{k+1} = E_k + m_k and L_{k+1} = L_k + M_k. Whatever the detectors do, the light is green
// during [L_k, E_k + m_k] of a green block (the latest it can start, the earliest it can end), and this is
// the only window reported. For the block that is running, its earliest end is the later of SUMO's next
// switch (the logic will not decide before) and min duration minus the time already spent (when known),
// its latest end is max duration minus the time spent (or the full max when the time spent is unknown).
// Phases are taken in index order (the `next` lists of NEMA-like programs are not followed).
//
// The paper's yellow rule: a yellow counts as green only when the car cannot stop before the line at a
// comfortable deceleration, i.e. its critical braking distance v^2 / (2 a_comf) reaches the stop line
// (distance_m); otherwise yellow is red. Only the yellow that is running, or the next one when green is
// running, is judged against the car's present speed and distance (as FixedTimeSignal::forecast does in
// controller/route); any later yellow is red, since by then the car has had time to plan a stop.
//
// All times are absolute simulation times (s); windows are [start, end), sorted, merged, clipped to
// [t_now, t_now + horizon].
#include <string>
#include <vector>

#include "cosim/traffic_sim.hpp"
#include "route/route.hpp"

namespace eco::cosim {

struct SpatOptions {
  double horizon_s = 80.0;              // t_f (paper: 80 s for a 200 m horizon)
  double comfortable_decel_mps2 = 3.0;  // a_comf of the yellow rule (DpSettings::yellow_decel_mps2)
  // Permissive yellow: a car may enter in a yellow that ends a green as long as, at the yellow's onset, it
  // could not have stopped at this deceleration (SUMO's driver brakes for a yellow it can stop at with its
  // vType's decel): the first v / (2 b) s of the yellow count as green, v the car's present speed (the
  // forecast is made again at every solve, so a car that slows down sees its entry time shrink). 0: none.
  double yellow_entry_decel_mps2 = 0.0;
};

// One signal's forecast with what the bridge knows about it.
struct SignalWindows {
  std::string tls_id;
  int link_index = -1;
  int route_signal_id = -1;  // the Route's signal id (RouteGeometry::matchSignal), -1 until matched
  double distance_m = 0.0;   // ego front to stop line at t_now
  char state_now = 'r';
  bool exact = true;                           // fixed-time (exact) or conservative (actuated, other)
  bool yellow_as_green = false;                // the running yellow was counted as green (car cannot stop)
  std::vector<eco::route::GreenWindow> green;  // absolute time
};

// The forecast of one signal from its live program. speed_mps and distance_m are the ego's now (for the
// yellow rules). Throws std::invalid_argument when link_index is outside the program's state strings or
// the program has no phases (naming the signal).
SignalWindows forecastSignal(const SignalProgram& program, int link_index, double t_now_s, double distance_m,
                             double speed_mps, const SpatOptions& options);

// All signals ahead, nearest first.
std::vector<SignalWindows> forecastSignals(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                           const SpatOptions& options);

// True when t_s is inside a green window.
bool isGreenAt(const SignalWindows& w, double t_s);

// The DP's type, its windows clipped to [t_now_s, t_now_s + horizon_s]. Each signal goes in under its
// route_signal_id; those still at -1 (not on the Route) are left out.
eco::route::SpatForecast toRouteForecast(const std::vector<SignalWindows>& windows, double t_now_s, double horizon_s);

}  // namespace eco::cosim
