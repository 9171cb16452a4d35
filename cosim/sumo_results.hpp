// Typed reads of SUMO's subscription results (libsumo::TraCIResults: variable id -> value), for SumoSimBase.
//
// SumoSimBase subscribes to what it reads every step (the simulation's time and vehicle lists, every
// signal's phase, program and next switch, the ego's state), so that one TraCI round trip, the step itself,
// carries them all: a value read on its own costs a round trip to the SUMO server each (about 30 us on
// the development VM), and a step read about 40 of them for the baseline and 200 for dp-mpc.
//
// Requires <libsumo/libsumo.h> or <libsumo/libtraci.h> included first (the data types are the same).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace eco::cosim::detail {

// The variables subscribed to, and in which domain.
inline const std::vector<int>& simulationVariables() {
  static const std::vector<int> v{libsumo::VAR_TIME, libsumo::VAR_DEPARTED_VEHICLES_IDS,
                                  libsumo::VAR_ARRIVED_VEHICLES_IDS, libsumo::VAR_TELEPORT_STARTING_VEHICLES_IDS,
                                  libsumo::VAR_COLLIDING_VEHICLES_NUMBER};
  return v;
}
inline const std::vector<int>& signalVariables() {
  static const std::vector<int> v{libsumo::TL_CURRENT_PHASE, libsumo::TL_CURRENT_PROGRAM, libsumo::TL_NEXT_SWITCH};
  return v;
}
inline const std::vector<int>& egoVariables() {
  static const std::vector<int> v{
      libsumo::VAR_SPEED,      libsumo::VAR_ACCELERATION, libsumo::VAR_SLOPE,         libsumo::VAR_LANE_ID,
      libsumo::VAR_LANEPOSITION, libsumo::VAR_ROUTE_INDEX, libsumo::VAR_DISTANCE,     libsumo::VAR_ALLOWED_SPEED,
      libsumo::VAR_SPEED_WITHOUT_TRACI, libsumo::VAR_ROAD_ID, libsumo::VAR_LANE_INDEX};
  return v;
}

// The value of `var` in `r` as T (TraCIDouble, TraCIInt, TraCIString, TraCIStringList); a TraCIException
// naming the variable when SUMO sent none or one of another type.
template <class T>
const T& resultOf(const libsumo::TraCIResults& r, int var) {
  const auto it = r.find(var);
  const T* value = it == r.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
  if (value == nullptr) {
    char what[96];
    std::snprintf(what, sizeof what, "subscription result of variable 0x%02x %s", var,
                  it == r.end() ? "missing" : "of an unexpected type");
    throw libsumo::TraCIException(what);
  }
  return *value;
}

inline double doubleOf(const libsumo::TraCIResults& r, int var) { return resultOf<libsumo::TraCIDouble>(r, var).value; }
inline int intOf(const libsumo::TraCIResults& r, int var) { return resultOf<libsumo::TraCIInt>(r, var).value; }
inline const std::string& stringOf(const libsumo::TraCIResults& r, int var) {
  return resultOf<libsumo::TraCIString>(r, var).value;
}
inline const std::vector<std::string>& stringsOf(const libsumo::TraCIResults& r, int var) {
  return resultOf<libsumo::TraCIStringList>(r, var).value;
}

}  // namespace eco::cosim::detail
