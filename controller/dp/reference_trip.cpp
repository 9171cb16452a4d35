#include "dp/reference_trip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace eco::dp {
namespace {

constexpr double kMaxTrip_s = 86400.0;
constexpr double kAtLine_m = 0.05;  // closer than this to its stop point, nearly at rest: stopped there

// Times within this of a window's bound count as at it: the sum of 0.1 s steps falls either side of a phase change
// SUMO makes at that step (mixed TL01's green ends at 152.0 s; the steps from 120.1 s reached it a hair below and
// judged the yellow a step, 2 m, late: crossed instead of stopped for).
constexpr double kTimeTolerance_s = 1e-6;

bool greenAt(const CorridorSignal* sig, double t_s) {
  if (!sig || t_s >= sig->known_until_s - kTimeTolerance_s) return true;
  return std::any_of(sig->green.begin(), sig->green.end(), [&](const route::GreenWindow& w) {
    return w.start_s - kTimeTolerance_s <= t_s && t_s < w.end_s - kTimeTolerance_s;
  });
}

// The first time from t_s on at which sig shows green (its windows sorted; open from known_until_s).
double nextGreen_s(const CorridorSignal* sig, double t_s) {
  if (greenAt(sig, t_s)) return t_s;
  for (const route::GreenWindow& w : sig->green) {
    if (w.start_s >= t_s - kTimeTolerance_s) return std::min(w.start_s, sig->known_until_s);
  }
  return std::max(t_s, sig->known_until_s);
}

// The driver along the route: its state and the feature it drives towards.
struct Drive {
  const route::Route& route;
  const std::vector<double>& line_m;
  const std::vector<CorridorSignal>& signals;
  const ReferenceDriver& d;
  double x_m = 0.0, v_mps = 0.0, t_s = 0.0;
  double a_mps2 = 0.0;     // the last step's acceleration (the jerk limit's start)
  int feature = -1;        // station of the next feature ahead; -1 before the first search, stations(): none left
  bool committed = false;  // it goes through the feature ahead (too near to stop when it changed; stood there)
  bool met_unknown = false;  // a signal it drove towards was past its known span there

  double lineOf(int k) const { return !line_m.empty() && line_m[k] >= 0.0 ? line_m[k] : k * route.dd_m; }
  const CorridorSignal* signalAt(int k) const {
    for (const CorridorSignal& s : signals) {
      if (s.signal_id == route.signal_id[k]) return &s;
    }
    return nullptr;
  }
  void findFeature() {
    committed = false;
    for (int k = std::max(feature + 1, 0); k < route.stations(); ++k) {
      if (route.feature[k] != route::Feature::kNone && lineOf(k) > x_m + 1e-6) {
        feature = k;
        return;
      }
    }
    feature = route.stations();
  }
  int stationAt(double x) const {
    return std::clamp(static_cast<int>(std::lround(x / route.dd_m)), 0, route.stations() - 1);
  }

  // Where it stops for the feature ahead: its line less the gap.
  double stopAt_m() const { return lineOf(feature) - d.line_gap_m; }

  // Whether the car must stop at the feature ahead now (a stop sign not yet stood at; a signal not green it can
  // still stop for).
  bool mustStop() {
    if (feature >= route.stations() || committed) return false;
    if (route.feature[feature] == route::Feature::kStopSign) return true;
    const CorridorSignal* sig = signalAt(feature);
    met_unknown = met_unknown || !sig || t_s >= sig->known_until_s - kTimeTolerance_s;
    if (greenAt(sig, t_s)) return false;
    const double gap_m = std::max(lineOf(feature) - x_m, 1e-6);
    committed = v_mps * v_mps / (2.0 * gap_m) > d.stop_decel_mps2;
    return !committed;
  }

  // The acceleration of this step: the free road's, capped by each lower limit ahead and the line to stop at.
  double accel_mps2(bool stop) const {
    const float v_lim = route.v_max_mps[stationAt(x_m)];
    double a = v_lim > 0.0f ? d.accel_max_mps2 * (1.0 - std::pow(v_mps / v_lim, d.accel_exponent)) : -d.brake_mps2;
    a = std::clamp(a, -d.brake_mps2, std::max(a_mps2, 0.0) + d.jerk_max_mps3 * d.step_s);
    const double reach_m = v_mps * v_mps / (2.0 * d.brake_mps2) + 2.0 * route.dd_m;
    for (int k = stationAt(x_m) + 1; k < route.stations() && k * route.dd_m - x_m <= reach_m; ++k) {
      const double v_next = route.v_max_mps[k];
      const double gap_m = k * route.dd_m - 0.5 * route.dd_m - x_m;
      if (v_next >= v_mps || gap_m <= 0.0) continue;
      const double need = (v_mps * v_mps - v_next * v_next) / (2.0 * gap_m);
      if (need >= d.brake_mps2) a = std::min(a, -need);
    }
    if (stop) {
      const double gap_m = std::max(stopAt_m() - x_m, 1e-6);
      const double need = v_mps * v_mps / (2.0 * gap_m);
      if (need >= d.brake_mps2 || gap_m <= v_mps * d.step_s) a = std::min(a, -need);
    }
    return a;
  }

  // At the stop point at a standstill: stands (a stop sign's wait, a signal's red), then drives on to the line
  // whatever the feature shows (a stop sign stood at, a green).
  void standAtLine() {
    x_m = std::max(x_m, stopAt_m());
    v_mps = 0.0;
    a_mps2 = 0.0;
    t_s = route.feature[feature] == route::Feature::kStopSign ? t_s + d.stop_sign_wait_s
                                                               : nextGreen_s(signalAt(feature), t_s);
    committed = true;
  }
};

}  // namespace

ReferenceTrip referenceTrip(const route::Route& route, const std::vector<double>& line_m, int station, float v_mps,
                            double t_s, const std::vector<CorridorSignal>& signals, const ReferenceDriver& driver) {
  if (station < 0 || station >= route.stations()) {
    throw std::invalid_argument("reference trip: station " + std::to_string(station) + " outside 0 .. " +
                                std::to_string(route.stations() - 1) + " of route '" + route.name + "'");
  }
  if (!line_m.empty() && static_cast<int>(line_m.size()) != route.stations()) {
    throw std::invalid_argument("reference trip: " + std::to_string(line_m.size()) + " line positions for " +
                                std::to_string(route.stations()) + " stations");
  }
  if (!(driver.accel_max_mps2 > 0.0 && driver.accel_exponent > 0.0 && driver.stop_decel_mps2 > 0.0 &&
        driver.brake_mps2 > 0.0 && driver.jerk_max_mps3 > 0.0 && driver.stop_sign_wait_s >= 0.0 &&
        driver.line_gap_m >= 0.0 && driver.step_s > 0.0)) {
    throw std::invalid_argument("reference trip: the driver's accelerations and step must be > 0");
  }
  Drive car{route, line_m, signals, driver, station * route.dd_m, std::max(0.0f, v_mps), t_s};
  car.findFeature();
  const double end_m = route.length_m();
  while (car.x_m < end_m) {
    if (car.t_s - t_s > kMaxTrip_s) {
      throw std::runtime_error("reference trip: route '" + route.name + "' does not end within a day");
    }
    const bool stop = car.mustStop();
    if (stop && car.stopAt_m() - car.x_m < kAtLine_m + car.v_mps * driver.step_s &&
        car.v_mps < driver.brake_mps2 * driver.step_s + 0.1) {
      car.standAtLine();
      continue;
    }
    car.a_mps2 = car.accel_mps2(stop);
    const double v_next = std::max(0.0, car.v_mps + car.a_mps2 * driver.step_s);
    const double dx_m = 0.5 * (car.v_mps + v_next) * driver.step_s;
    if (car.x_m + dx_m >= end_m) return {car.t_s + driver.step_s * (end_m - car.x_m) / dx_m, !car.met_unknown};
    car.x_m += dx_m;
    car.v_mps = v_next;
    car.t_s += driver.step_s;
    if (stop && car.x_m > car.stopAt_m()) car.x_m = car.stopAt_m();  // stops at, not past, it
    if (car.feature < route.stations() && car.x_m >= car.lineOf(car.feature)) car.findFeature();
  }
  return {car.t_s, !car.met_unknown};
}

}  // namespace eco::dp
