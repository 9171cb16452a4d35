#include "cosim/runner/oracle_timings.hpp"

#include <algorithm>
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

// Beyond the log, the signal's last logged cycle again and again: the period between its last two complete green
// starts and the last complete green's length (a green still running when the log ends is completed to that
// length). Fewer than two complete greens: nothing is added (red beyond the log).
void repeatLastCycle(dp::CorridorSignal* s, double until_s) {
  std::vector<eco::route::GreenWindow>& g = s->green;
  const bool last_cut = !g.empty() && g.back().end_s >= s->known_until_s - kContiguous_s;
  const size_t complete = g.size() - (last_cut ? 1 : 0);
  if (complete < 2) return;
  const double period_s = g[complete - 1].start_s - g[complete - 2].start_s;
  const double green_s = g[complete - 1].end_s - g[complete - 1].start_s;
  if (!(period_s > green_s) || !(green_s > 0.0)) return;
  if (last_cut) g.back().end_s = std::max(g.back().end_s, g.back().start_s + green_s);
  for (double a = g.back().start_s + period_s; a < until_s; a += period_s) g.push_back({a, a + green_s});
  s->known_until_s = until_s;
}

}  // namespace

std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g,
                                                  double repeat_until_s) {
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
    if (cell.size() != 5 || cell[4].size() != 1) {
      throw std::runtime_error(where + ": expected 5 fields, the last one state letter");
    }
    const int id = g.matchSignal(cell[0], number(cell[1], where));
    if (id < 0) {
      throw std::runtime_error(where + ": signal " + cell[0] + " at " + cell[1] + " m is not on the ego's route");
    }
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
  for (dp::CorridorSignal& s : out) repeatLastCycle(&s, repeat_until_s);
  return out;
}

}  // namespace eco::cosim
