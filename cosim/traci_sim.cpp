// TraciSim: the SumoSimBase body over libtraci's API (namespace libtraci). LIBTRACI must be defined before
// any SUMO header in this translation unit: libtraci.h does that, and it is the only SUMO header we include.
#include "cosim/traci_sim.hpp"

#include <libsumo/libtraci.h>

#include <csignal>

#include "cosim/runner/sumo_args.hpp"
#include "cosim/traci_timeouts.hpp"
#include "cosim/traffic_sim.hpp"
// clang-format off
#include "cosim/sumo_sim_impl.inc"
// clang-format on

namespace eco::cosim {
namespace {

struct TraciApi {
  using Simulation = libtraci::Simulation;
  using Vehicle = libtraci::Vehicle;
  using VehicleType = libtraci::VehicleType;
  using Route = libtraci::Route;
  using Edge = libtraci::Edge;
  using Lane = libtraci::Lane;
  using TrafficLight = libtraci::TrafficLight;
  using InductionLoop = libtraci::InductionLoop;
};

class TraciSim final : public detail::SumoSimBase<TraciApi> {
 public:
  TraciSim() : SumoSimBase("traci") {}
  ~TraciSim() override { close(); }

  void start(const SimStartSpec& spec) override {
    // A write to a socket whose peer is gone (a port nobody listens on, SUMO quitting mid-run) raises
    // SIGPIPE, which would kill the whole run without a word; ignored, the write fails with EPIPE, libtraci
    // throws, and we report a SimFatalError and keep the trace. Process-wide, and harmless for the rest.
    std::signal(SIGPIPE, SIG_IGN);
    try {
      connect(spec);
    } catch (const SimError& e) {
      throw SimFatalError(e.what());  // nothing to recover before the simulation runs
    }
    afterStart();
  }

 private:
  void connect(const SimStartSpec& spec) {
    if (spec.port > 0) {
      name_ = "traci " + spec.host + ":" + std::to_string(spec.port);
      const std::string where = spec.host + ":" + std::to_string(spec.port);
      ConnectWatchdog watch(spec.port, spec.read_timeout_s);
      try {
        guard("simulation.init", where, [&] {
          libtraci::Simulation::init(spec.port, spec.connect_retries, spec.host);
          return 0;
        });
      } catch (const std::exception&) {
        if (!watch.fired()) throw;
        throw SimFatalError("traci " + where + ": connected, but no answer to the handshake within " +
                            std::to_string(static_cast<int>(spec.read_timeout_s)) +
                            " s (is it a SUMO --remote-port? --sumo-timeout sets the limit)");
      }
      if (setReadTimeouts(spec.port, spec.read_timeout_s) == 0) {
        throw SimFatalError("traci " + where + ": connected, but its socket was not found to set the read time limit");
      }
      socket_note_ = " (SUMO quit, or gave no answer within " + std::to_string(static_cast<int>(spec.read_timeout_s)) +
                     " s: --sumo-timeout sets the limit)";
    } else {
      if (spec.sumocfg_path.empty())
        throw SimFatalError("traci: no SUMO configuration given (SimStartSpec.sumocfg_path)");
      guard("simulation.start", spec.sumocfg_path, [&] {
        libtraci::Simulation::start(detail::sumoArgs(spec.sumo_binary, spec), -1, spec.connect_retries);
        return 0;
      });
    }
  }
};

}  // namespace

std::unique_ptr<TrafficSim> makeTraciSim() { return std::make_unique<TraciSim>(); }

}  // namespace eco::cosim
