#pragma once
// TraciSim: SUMO in another process, through libtraci (TraCI over TCP).
//
// start(spec) with spec.port > 0 connects to a SUMO the user started with `--remote-port spec.port` on
// spec.host (it already has its configuration; spec.sumocfg_path and extra_args are ignored then). With
// spec.port <= 0 it launches spec.sumo_binary with the configuration and arguments and connects to it.
// A port nobody listens on gives SimFatalError after spec.connect_retries tries (one per second).
//
// libtraci and libsumo share one header set (namespace chosen by LIBTRACI); this class is compiled in its
// own translation unit with LIBTRACI defined, so both can live in one binary (see cosim/README.md).
#include <memory>

#include "cosim/traffic_sim.hpp"

namespace eco::cosim {

std::unique_ptr<TrafficSim> makeTraciSim();

}  // namespace eco::cosim
