// LibsumoSim: the SumoSimBase body over libsumo's API (namespace libsumo).
#include "cosim/libsumo_sim.hpp"

#include <libsumo/libsumo.h>

#include <atomic>

#include "cosim/runner/sumo_args.hpp"
#include "cosim/traffic_sim.hpp"
// clang-format off
#include "cosim/sumo_sim_impl.inc"
// clang-format on

namespace eco::cosim {
namespace {

struct LibsumoApi {
  using Simulation = libsumo::Simulation;
  using Vehicle = libsumo::Vehicle;
  using VehicleType = libsumo::VehicleType;
  using Route = libsumo::Route;
  using Edge = libsumo::Edge;
  using Lane = libsumo::Lane;
  using TrafficLight = libsumo::TrafficLight;
  using InductionLoop = libsumo::InductionLoop;
};

// libsumo's simulation is process-wide; this flag keeps two LibsumoSims from sharing it by accident.
std::atomic<bool> g_libsumo_in_use{false};

class LibsumoSim final : public detail::SumoSimBase<LibsumoApi> {
 public:
  LibsumoSim() : SumoSimBase("libsumo") {}
  ~LibsumoSim() override { close(); }

  void start(const SimStartSpec& spec) override {
    if (spec.sumocfg_path.empty())
      throw SimFatalError("libsumo: no SUMO configuration given (SimStartSpec.sumocfg_path)");
    if (g_libsumo_in_use.exchange(true)) {
      throw SimFatalError("libsumo: a simulation is already running in this process (libsumo holds one at a time)");
    }
    owns_ = true;
    try {
      guard("simulation.start", spec.sumocfg_path, [&] {
        libsumo::Simulation::start(detail::sumoArgs("sumo", spec));
        return 0;
      });
    } catch (const SimError& e) {
      // SUMO reports a bad configuration as a TraCIException; for start() nothing is left to recover.
      release();
      throw SimFatalError(e.what());
    } catch (...) {
      release();
      throw;
    }
    afterStart();
  }

  void close() override {
    SumoSimBase::close();
    release();
  }

 private:
  void release() {
    if (owns_) g_libsumo_in_use = false;
    owns_ = false;
  }
  bool owns_ = false;
};

}  // namespace

std::unique_ptr<TrafficSim> makeLibsumoSim() { return std::make_unique<LibsumoSim>(); }
bool libsumoBuiltIn() { return true; }

std::string libsumoVersion() { return libsumo::Simulation::getVersion().second; }

}  // namespace eco::cosim
