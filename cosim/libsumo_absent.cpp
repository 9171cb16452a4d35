// The client-only build's stand-in for libsumo_sim.cpp: no embedded SUMO; the runner launches a server.
#include <cstdio>
#include <memory>
#include <string>

#include "cosim/libsumo_sim.hpp"

namespace eco::cosim {

std::unique_ptr<TrafficSim> makeLibsumoSim() {
  throw SimFatalError("libsumo: this ecodrive is built client-only (libtraci, no libsumo); use a SUMO server");
}
bool libsumoBuiltIn() { return false; }

// The server's first line of `sumo --version` ("Eclipse SUMO sumo Version 1.15.0") in libsumo's form.
std::string libsumoVersion() {
  const std::string cmd = std::string("'") + ECO_SUMO_SERVER + "' --version 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  char line[256] = {0};
  if (!pipe || !std::fgets(line, sizeof line, pipe.get())) {
    return std::string("SUMO (unknown: ") + ECO_SUMO_SERVER + " --version gave nothing)";
  }
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::string key = "Version ";
  const auto at = text.find(key);
  return at == std::string::npos ? text : "SUMO " + text.substr(at + key.size());
}

}  // namespace eco::cosim
