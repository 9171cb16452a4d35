// Signal programs and a one-signal road shared by the SPaT, SPaT-feed, eco-approach and oracle-timing tests.
#pragma once

#include <string>

#include "cosim/route_geometry.hpp"
#include "cosim/traffic_sim.hpp"

namespace eco::cosim::fixture {

inline SignalPhase phase(const std::string& state, double d, double mn = -1, double mx = -1) {
  return SignalPhase{state, d, mn < 0 ? d : mn, mx < 0 ? d : mx};
}

// Signal "F", 60 s cycle on link 0: 30 s green, 4 s yellow, 26 s red.
inline SignalProgram fixedProgram(int current, double to_switch_s) {
  SignalProgram p;
  p.tls_id = "F";
  p.type = SignalProgramType::kFixedTime;
  p.phases = {phase("G", 30), phase("y", 4), phase("r", 26)};
  p.current_phase = current;
  p.time_to_next_switch_s = to_switch_s;
  return p;
}

// Signal "A", actuated: arterial green 10..40 s, yellow 4 s, cross green 10..30 s, all-red 2 s.
inline SignalProgram actuatedProgram(int current, double elapsed_s, double to_switch_s) {
  SignalProgram p;
  p.tls_id = "A";
  p.type = SignalProgramType::kActuated;
  p.phases = {phase("G", 10, 10, 40), phase("y", 4), phase("r", 10, 10, 30), phase("r", 2)};
  p.current_phase = current;
  p.elapsed_in_phase_s = elapsed_s;
  p.elapsed_known = true;
  p.time_to_next_switch_s = to_switch_s;
  return p;
}

// One straight 1 km road at 15 m/s with signal "tl" at 500 m.
inline RouteGeometry oneSignalRoad() {
  RouteGeometry g;
  g.length_m = 1000.0;
  g.spans.push_back(RouteSpan{"e_0", "e", false, 0, 0.0, 1000.0, 15.0});
  g.signals.push_back(RouteSignalRef{0, "tl", 0, 500.0});
  return g;
}

}  // namespace eco::cosim::fixture
