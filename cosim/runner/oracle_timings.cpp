#include "cosim/runner/oracle_timings.hpp"

#include <algorithm>
#include <cmath>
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

// Appends [a, b) to w, merged with the last interval where they touch.
void appendMerged(std::vector<route::GreenWindow>* w, double a, double b) {
  if (!w->empty() && a - w->back().end_s < kContiguous_s) {
    w->back().end_s = std::max(w->back().end_s, b);
  } else {
    w->push_back({a, b});
  }
}

}  // namespace

void addYellowEntry(dp::CorridorSignal* s, const std::vector<route::GreenWindow>& yellows, double entry_s) {
  if (!(entry_s > 0.0)) return;
  auto y = yellows.begin();
  for (route::GreenWindow& g : s->green) {
    // The yellow that ends after this green and began by its end (a green given part of it already included).
    while (y != yellows.end() && y->end_s <= g.end_s + kContiguous_s) ++y;
    if (y != yellows.end() && y->start_s <= g.end_s + kContiguous_s) {
      g.end_s = std::max(g.end_s, std::min(y->start_s + entry_s, y->end_s));
    }
  }
}

std::vector<route::GreenWindow> yellowIntervals(const std::vector<PhaseEvent>& phases, double t_now_s) {
  std::vector<route::GreenWindow> out;
  double start_s = phases.empty() || std::isnan(phases.front().start_s) ? t_now_s : phases.front().start_s;
  for (const PhaseEvent& p : phases) {
    if (isYellowState(p.state)) appendMerged(&out, start_s, p.min_end_s);
    start_s = p.min_end_s;
  }
  return out;
}

std::vector<dp::CorridorSignal> readLoggedTimings(const std::string& path, const RouteGeometry& g,
                                                  double repeat_until_s, const std::vector<double>& yellow_entry_s) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read the signal log (signals.csv of a first run)");
  std::vector<dp::CorridorSignal> out(g.signals.size());
  std::vector<std::vector<route::GreenWindow>> yellow(g.signals.size());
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
    if (cell[4] == "G" || cell[4] == "g") appendMerged(&s.green, a, b);
    if (cell[4] == "y" || cell[4] == "Y") appendMerged(&yellow[id], a, b);
  }
  for (size_t i = 0; i < out.size(); ++i) {
    if (i < yellow_entry_s.size()) addYellowEntry(&out[i], yellow[i], yellow_entry_s[i]);
    repeatLastCycle(&out[i], repeat_until_s);
  }
  return out;
}

}  // namespace eco::cosim
