#include "cosim/runner/oracle_timings.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace eco::cosim {
namespace {

constexpr const char* kHeader = "signal_id,position_m,t_start_s,t_end_s,state";
constexpr double kContiguous_s = 1e-3;  // intervals this close continue each other

double number(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw std::runtime_error(where + ": '" + text + "' is not a number");
  return v;
}

}  // namespace

std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read the signal log (signals.csv of a first run)");
  std::vector<dp::CorridorSignal> out(g.signals.size());
  for (size_t i = 0; i < out.size(); ++i) out[i].signal_id = static_cast<int>(i);
  std::string line;
  if (!std::getline(f, line) || line != kHeader) {
    throw std::runtime_error(path + ": line 1: expected the header '" + kHeader + "'");
  }
  for (int n = 2; std::getline(f, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ": line " + std::to_string(n);
    std::vector<std::string> cell;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cell.push_back(c);
    if (cell.size() != 5 || cell[4].size() != 1) throw std::runtime_error(where + ": expected 5 fields, the last one state letter");
    const int id = g.matchSignal(cell[0], number(cell[1], where));
    if (id < 0) throw std::runtime_error(where + ": signal " + cell[0] + " at " + cell[1] + " m is not on the ego's route");
    const double a = number(cell[2], where), b = number(cell[3], where);
    dp::CorridorSignal& s = out[id];
    s.known_until_s = std::max(s.known_until_s, b);
    if (cell[4] != "G" && cell[4] != "g") continue;
    if (!s.green.empty() && a - s.green.back().end_s < kContiguous_s) {
      s.green.back().end_s = std::max(s.green.back().end_s, b);
    } else {
      s.green.push_back({a, b});
    }
  }
  return out;
}

}  // namespace eco::cosim
