#pragma once
// LibsumoSim: SUMO embedded in this process through libsumo (the default TrafficSim).
//
// libsumo holds one simulation per process (its API is static), so at most one LibsumoSim may be started
// at a time; a second start() while one runs throws SimFatalError. Link: eco_cosim (SUMO::libsumocpp).
// In the client-only build (no libsumo) makeLibsumoSim() throws SimFatalError and libsumoBuiltIn() is false:
// the runner then launches a SUMO server over libtraci instead (libsumo_absent.cpp).
#include <memory>
#include <string>

#include "cosim/traffic_sim.hpp"

namespace eco::cosim {

std::unique_ptr<TrafficSim> makeLibsumoSim();
bool libsumoBuiltIn();

// The version of the linked libsumo, as it names itself ("SUMO 1.15.0"); needs no running simulation. In the
// client-only build: the server's, from its `--version`.
std::string libsumoVersion();

}  // namespace eco::cosim
