#pragma once
// SPaT forecast: from a signal's live program (what SUMO holds now) to its green windows over the next t_f
// seconds, as the DP needs them (eco::route::SpatForecast, controller/route/route.hpp).
//
// Fixed-time programs: exact. The current phase ends at SUMO's next switch; the following phases follow
// in program order with their durations.
//
// Actuated programs. Phases are grouped into blocks of
// equal colour for the ego's link (consecutive green phases form one green block, and so on). Block k
// starts at some time in [E_k, L_k] and lasts between m_k and M_k seconds (sums of the phases' min and max
// durations), so E_{k+1} = E_k + m_k and L_{k+1} = L_k + M_k. Whatever the detectors do, the light is green
// during [L_k, E_k + m_k] of a green block (the latest it can start, the earliest it can end), and this is
// the robust window. For the block that is running, its earliest end is the later of SUMO's next
// switch (the logic will not decide before) and min duration minus the time already spent (when known),
// its latest end is max duration minus the time spent (or the full max when the time spent is unknown).
// Phases are taken in index order (the `next` lists of NEMA-like programs are not followed).
// The car's own extension (time-gap actuation, SignalProgram::detector_lead_s): a running green on the car's
// link ends no earlier than the next switch, and a car that passes its detector by then holds it max_gap
// longer. A crossing at the line by next switch + min(lead, max_gap), the lead the detector-to-line time at the
// lane's limit, has passed the detector by the next switch at any speed up to the limit, and its own gap holds
// the green while it drives the rest at no less than the detector's distance over max_gap (10 m/s for 31 m and
// 3 s); so that is the running green's earliest end for the car, unless the permissive yellow entry below
// already reaches later (the two do not add: a car late for the detector meets the yellow at the next switch).
//
// What it knows, as a roadside unit's SPaT message (SAE J2735 MovementEvent) says it: for each coming phase
// (PhaseEvent), and so for each block (SpatEvent), a minimum, a maximum and a likely end time with a
// confidence. The likely duration of a phase is learned from what the signal did earlier in the run
// (SpatHistory): the mean d of the durations seen (for the running phase, of those at least as long as the
// time already spent in it), with variance
// s^2 = var_seen + s0^2 / (n + 1), s0 = (max - min) / sqrt(12) the spread known before any is seen (a
// duration equally likely anywhere in [min, max]), n the count;
// with none seen, the program's nominal duration and s0. Blocks add means and variances. The confidence is
// P(|end - likely| <= kLikelyTolerance_s) of a normal law with that spread (1 for an exact end).
//
// Green windows from the message (greenWindows), two readings:
//  - robust: [latest possible start, earliest possible end] of each green block, as above;
//  - chance-constrained (SpatOptions::chance, the default): the green of block k is taken from the start
//    quantile to the end quantile, [clamp(likely_start + z s_start, E_k, L_k), clamp(likely_end - z s_end,
//    E_k + m_k, L_k + M_k)], z = SpatOptions::chance_z (1.645: each bound is passed with probability 5 %).
//    It holds the robust window and equals it for exact signals (s = 0); before anything is learned z s0
//    is about half of [min, max]. Where that is empty, a kDepartureOnly_s window at its start lets a
//    car stopped at the line leave there in the DP's plan. A crossing so planned may meet the end of green early; the car then
//    sees a yellow, which it crosses only where it cannot stop (the yellow rule below), else it stops.
//
// The paper's yellow rule: a yellow counts as green only when the car cannot stop before the line at a
// comfortable deceleration, i.e. its critical braking distance v^2 / (2 a_comf) reaches the stop line
// (distance_m); otherwise yellow is red. Only the yellow that is running, or the next one when green is
// running, is judged against the car's present speed and distance (as FixedTimeSignal::forecast does in
// controller/route); any later yellow is red, since by then the car has had time to plan a stop.
//
// Two steps, so that a recorded feed (spat_feed.hpp) goes through the same code as the live controllers:
//  - phaseEvents: the message as a roadside unit sends it, one PhaseEvent per coming phase of the link with
//    its SUMO state, its end bounds, likely end and confidence; it does not depend on the car.
//  - signalWindows: the yellow rule against the car's speed and distance turns the phases into crossing
//    intervals (SpatEvent, equal colours merged), and greenWindows reads their windows.
//
// All times are absolute simulation times (s); windows are [start, end), sorted, merged, clipped to
// [t_now, t_now + horizon].
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cosim/spat_history.hpp"
#include "cosim/traffic_sim.hpp"
#include "dp/horizon_problem.hpp"
#include "route/route.hpp"

namespace eco::cosim {

// SUMO's driver brakes for a yellow it can stop at with its vType's decel (dp::kDriverStopDecel_mps2): what it
// could not stop for, the DP may plan to enter as well (SpatOptions::yellow_entry_decel_mps2 of a run).
constexpr double kYellowEntryDecel_mps2 = dp::kDriverStopDecel_mps2;

// The permissive yellow's entry time of a car at speed_mps: the first v / (2 b) s of a yellow count as green
// (SpatOptions::yellow_entry_decel_mps2 = b; 0: none).
inline double yellowEntry_s(double speed_mps, double decel_mps2) {
  return decel_mps2 > 0.0 ? speed_mps / (2.0 * decel_mps2) : 0.0;
}

struct SpatOptions {
  double horizon_s = 80.0;              // t_f (paper: 80 s for a 200 m horizon)
  double comfortable_decel_mps2 = 3.0;  // a_comf of the yellow rule (DpSettings::yellow_decel_mps2)
  // Permissive yellow: a car may enter in a yellow that ends a green as long as, at the yellow's onset, it
  // could not have stopped at this deceleration (SUMO's driver brakes for a yellow it can stop at with its
  // vType's decel): the first v / (2 b) s of the yellow count as green, v the car's present speed (the
  // forecast is made again at every solve, so a car that slows down sees its entry time shrink). 0: none.
  double yellow_entry_decel_mps2 = 0.0;
  bool chance = true;     // chance-constrained green windows (false: robust)
  double chance_z = 1.645;  // the one-sided normal quantile of a bound (1.645: 5 % each)
};

// A green block too uncertain for any window still gets one of this length (s) at its planned start (the
// chance reading): a car the DP stops at the line may leave there (the DP's stop waits for the next window
// start), while a crossing is never planned into it in practice. The controller holds the car at the line
// until the light is green.
constexpr double kDepartureOnly_s = 1e-3;

// The half-width of "likely" in an event's confidence (s).
constexpr double kLikelyTolerance_s = 2.0;

// One coming interval of the ego's link, as a SPaT message gives it (SAE J2735 MovementEvent: minEndTime,
// maxEndTime, likelyTime, confidence). Intervals are the blocks above, with the yellow rule applied: green
// means the car may cross (green, or a yellow it may enter), red that it may not. Absolute times (s).
struct SpatEvent {
  bool green = false;
  double min_end_s = 0.0;
  double max_end_s = 0.0;
  double likely_end_s = 0.0;
  double confidence = 1.0;  // P(|end - likely_end_s| <= kLikelyTolerance_s)
};

// The start of a phase that is not known (NaN).
constexpr double kUnknownStart_s = std::numeric_limits<double>::quiet_NaN();

// One coming phase of the ego's link before the yellow rule (SAE J2735 MovementEvent: eventState, startTime,
// minEndTime, maxEndTime, likelyTime, confidence). Ends are cumulative: each phase ends after the one before.
// Absolute times (s).
struct PhaseEvent {
  char state = 'r';                   // SUMO's link state (traffic_sim.hpp)
  double start_s = kUnknownStart_s;   // when it began: the running phase's where known, else NaN
  double min_end_s = 0.0;
  double max_end_s = 0.0;
  double likely_end_s = 0.0;
  double confidence = 1.0;  // P(|end - likely_end_s| <= kLikelyTolerance_s)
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
  std::vector<PhaseEvent> phases;              // the message: the running phase first (empty: none known)
  std::vector<SpatEvent> events;               // its crossing intervals (the yellow rule): the running one first
  std::vector<eco::route::GreenWindow> green;  // absolute time, from events (greenWindows)
};

// The forecast of one signal from its live program and what it did before (history: null = nothing
// learned). speed_mps and distance_m are the ego's now (for the yellow rules). Throws std::invalid_argument
// when link_index is outside the program's state strings or the program has no phases (naming the signal).
SignalWindows forecastSignal(const SignalProgram& program, int link_index, double t_now_s, double distance_m,
                             double speed_mps, const SpatOptions& options, const SpatHistory* history = nullptr);

// The message of one signal from its live program (history: null = nothing learned): the running phase and
// the following ones until the earliest end passes options.horizon_s. Throws like forecastSignal.
std::vector<PhaseEvent> phaseEvents(const SignalProgram& program, int link_index, double t_now_s,
                                    const SpatOptions& options, const SpatHistory* history = nullptr);

// A signal's forecast from its message (phases: the running one first, begun by t_now_s): the yellow rule
// against the car's speed_mps and distance_m, the car's own extension of a running green (own_extension_s:
// min(detector lead, max-gap), 0 where none is known), then greenWindows. exact: the signal is fixed-time.
// Throws std::invalid_argument (naming the signal) when phases is empty.
SignalWindows signalWindows(const std::string& tls_id, int link_index, std::vector<PhaseEvent> phases, bool exact,
                            double t_now_s, double distance_m, double speed_mps, const SpatOptions& options,
                            double own_extension_s = 0.0);

// The green windows of a message (the robust or the chance-constrained reading of SpatOptions), clipped to
// [t_now_s, t_now_s + options.horizon_s]. The running interval is events[0] and began before t_now_s.
std::vector<eco::route::GreenWindow> greenWindows(const std::vector<SpatEvent>& events, double t_now_s,
                                                  const SpatOptions& options);

// Who fills the SPaT of the signals ahead: the live signal controllers (LiveSpat), or a feed of recorded
// messages (RecordedSpat, spat_feed.hpp); both through signalWindows. The options, and so the span, are the
// caller's: one source serves a short and a long forecast of the same signals at the same time alike, and the
// windows of the short one are those of the long one up to its end (the phases beyond a span only add windows
// that start after it).
class SpatSource {
 public:
  virtual ~SpatSource() = default;
  // All signals ahead, nearest first. speed_mps: the ego's now; options.horizon_s: the span of their windows.
  virtual std::vector<SignalWindows> forecast(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                              const SpatOptions& options) = 0;
};

// The live controllers: each program as SUMO holds it, and what each signal did since observing began.
class LiveSpat final : public SpatSource {
 public:
  explicit LiveSpat(SpatHistory history = {}) : history_(std::move(history)) {}
  // Observes each program first (a second forecast at the same time learns nothing more).
  std::vector<SignalWindows> forecast(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                      const SpatOptions& options) override;
  // Learn from a program read at t_now_s (forecast() does it for the signals it is given).
  void observe(const SignalProgram& program, double t_now_s) { history_.observe(program, t_now_s); }

 private:
  SpatHistory history_;
};

// All signals ahead, nearest first, with nothing learned.
std::vector<SignalWindows> forecastSignals(const std::vector<SignalAhead>& ahead, double t_now_s, double speed_mps,
                                           const SpatOptions& options);

// True when t_s is inside a green window.
bool isGreenAt(const SignalWindows& w, double t_s);

// The DP's type, its windows clipped to [t_now_s, t_now_s + horizon_s]. Each signal goes in under its
// route_signal_id; those still at -1 (not on the Route) are left out.
eco::route::SpatForecast toRouteForecast(const std::vector<SignalWindows>& windows, double t_now_s, double horizon_s);

}  // namespace eco::cosim
