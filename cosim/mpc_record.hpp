#pragma once
// The MPC record: every horizon solve of one dp-mpc co-simulation (what DpMpc::step got and what it gave),
// written by the cosim runner (--record-mpc FILE) and read by `ecodrive mpc-replay`, which solves the same
// problem sequence again on any backend -- e.g. on a CUDA machine that has no SUMO -- and compares the
// commands and the solve times. Header-only, controller types only, so `ecodrive` includes it with or without
// SUMO (cosim/ is not built without SUMO, this header needs nothing of it).
//
// Text, one item per line; floats with %.9g (exact for float) and times with %.17g (exact for double):
//   ecodrive-mpc-record 6
//   grid <paper|coarse|NV,...>  horizon_steps <N>  dd <m>  tf <s>  v_max <m/s>  yellow_decel <m/s2>  soc_start <x>
//        gamma <g>  accel_max <m/s2>  lookahead_steps <N>  lookahead_tf <s>  v_min_moving <m/s>
//        corridor_dp <0|1>  corridor_margin <s>  soc_correction_efficiency <x>  late_cost <per s (format 5)>
//   route <name> <length_m> <dd_m>
//   speed <n>      then n lines: from_m v_max_mps v_min_mps
//   grade <n>      then n lines: from_m grade_rad
//   signals <n>    then n lines: id position_m
//   stops <n>      then n lines: position_m
//   corridor <station> <t_s> <deadline_s (format 5)> <n_signals> {<id> <known_until_s> <n_windows> {<start_s> <end_s>}}
//         (the corridor DP solved before the next solve; formats 3, without the corridor DP, and 4, without the
//         trip-time budget, are read too)
//   solve <station> <t_s> <v_mps> <soc> <use_corridor 0|1 (format 4)> <horizon_s> <n_signals>
//         {<id> <n_windows> {<start_s> <end_s>}}
//         -> <status> <feasible> <t_eng_nm> <t_bsg_nm> <v_target_mps> <solve_ms>
//   end <n_solves>   (format 6: the last line; a record without it, or with another count, was cut short and
//         is refused -- a full disk, a killed run)
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dp/work_limits.hpp"
#include "mpc/dp_mpc.hpp"
#include "route/route.hpp"

namespace eco::mpcrec {

struct Header {
  std::string grid = "paper";
  int horizon_steps = 20;
  float dd_m = 10.0f, tf_s = 80.0f, v_max_mps = 20.0f, yellow_decel_mps2 = 3.0f, soc_start = 0.5f, gamma = 0.8f;
  float accel_max_mps2 = dp::DpSettings{}.accel_max_mps2;
  int lookahead_steps = 0;  // 0: no look-ahead DP
  float lookahead_tf_s = 0.0f;
  float v_min_moving_mps = 4.0f;
  bool corridor_dp = false;
  float corridor_margin_s = 0.0f;
  float soc_correction_efficiency = 0.30f;  // the corridor DP's SoC price
  float late_cost_per_s = dp::CorridorOptions{}.late_cost_per_s;  // its price of arriving late
  route::RouteSpec route;
};

// A corridor-DP solve (DpMpc::solveCorridor's arguments).
struct CorridorSolve {
  int station = 0;
  double t_s = 0.0;
  std::vector<dp::CorridorSignal> signals;
  double arrival_deadline_s = dp::kNoDeadline_s;
};

struct Solve {
  std::vector<CorridorSolve> corridor_before;  // corridor-DP solves between the previous solve and this one
  mpc::MpcInput in;
  int status = 0;
  bool feasible = false;
  float t_eng_nm = 0.0f, t_bsg_nm = 0.0f, v_target_mps = 0.0f;
  double solve_ms = 0.0;
};

inline void writeHeader(std::ostream& o, const Header& h) {
  char b[400];
  o << "ecodrive-mpc-record 6\n";
  std::snprintf(b, sizeof b,
                "grid %s horizon_steps %d dd %.9g tf %.9g v_max %.9g yellow_decel %.9g soc_start %.9g gamma %.9g "
                "accel_max %.9g lookahead_steps %d lookahead_tf %.9g v_min_moving %.9g corridor_dp %d "
                "corridor_margin %.9g soc_correction_efficiency %.9g late_cost %.9g\n",
                h.grid.c_str(), h.horizon_steps, h.dd_m, h.tf_s, h.v_max_mps, h.yellow_decel_mps2, h.soc_start, h.gamma,
                h.accel_max_mps2, h.lookahead_steps, h.lookahead_tf_s, h.v_min_moving_mps, h.corridor_dp ? 1 : 0,
                h.corridor_margin_s, h.soc_correction_efficiency, h.late_cost_per_s);
  o << b;
  std::snprintf(b, sizeof b, "route %s %.9g %.9g\n", h.route.name.c_str(), h.route.length_m, h.route.dd_m);
  o << b << "speed " << h.route.speed.size() << "\n";
  for (const auto& z : h.route.speed) {
    std::snprintf(b, sizeof b, "%.9g %.9g %.9g\n", z.from_m, z.v_max_mps, z.v_min_mps);
    o << b;
  }
  o << "grade " << h.route.grade.size() << "\n";
  for (const auto& z : h.route.grade) {
    std::snprintf(b, sizeof b, "%.9g %.9g\n", z.from_m, z.grade_rad);
    o << b;
  }
  o << "signals " << h.route.signals.size() << "\n";
  for (const auto& s : h.route.signals) {
    std::snprintf(b, sizeof b, "%d %.9g\n", s.id, s.position_m);
    o << b;
  }
  o << "stops " << h.route.stop_signs_m.size() << "\n";
  for (float p : h.route.stop_signs_m) {
    std::snprintf(b, sizeof b, "%.9g\n", p);
    o << b;
  }
}

inline void writeCorridor(std::ostream& o, const CorridorSolve& c) {
  char b[96];
  std::snprintf(b, sizeof b, "corridor %d %.17g %.17g %zu", c.station, c.t_s, c.arrival_deadline_s, c.signals.size());
  o << b;
  for (const auto& sig : c.signals) {
    std::snprintf(b, sizeof b, " %d %.17g %zu", sig.signal_id, sig.known_until_s, sig.green.size());
    o << b;
    for (const auto& w : sig.green) {
      std::snprintf(b, sizeof b, " %.17g %.17g", w.start_s, w.end_s);
      o << b;
    }
  }
  o << "\n";
}

inline void writeSolve(std::ostream& o, const Solve& s) {
  char b[512];
  std::snprintf(b, sizeof b, "solve %d %.17g %.9g %.9g %d %.17g %zu", s.in.station, s.in.t_s, s.in.v_mps, s.in.soc,
                s.in.use_corridor ? 1 : 0, s.in.spat.horizon_s, s.in.spat.signals.size());
  o << b;
  for (const auto& sig : s.in.spat.signals) {
    o << " " << sig.signal_id << " " << sig.green.size();
    for (const auto& w : sig.green) {
      std::snprintf(b, sizeof b, " %.17g %.17g", w.start_s, w.end_s);
      o << b;
    }
  }
  std::snprintf(b, sizeof b, " -> %d %d %.9g %.9g %.9g %.4f\n", s.status, s.feasible ? 1 : 0, s.t_eng_nm, s.t_bsg_nm,
                s.v_target_mps, s.solve_ms);
  o << b;
}

// The end marker: the count of solve lines written before it.
inline void writeEnd(std::ostream& o, long n_solves) { o << "end " << n_solves << "\n"; }

// The largest record read (a run of a day on the paper grid is a few hundred MB).
inline constexpr std::uintmax_t kMaxRecordBytes = std::uintmax_t{4} << 30;

// Reads a whole record; throws std::runtime_error naming the file and line.
inline void read(const std::string& path, Header* h, std::vector<Solve>* solves) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": not a regular file (expected an MPC record written by --record-mpc)");
  }
  if (std::filesystem::file_size(path, ec) > kMaxRecordBytes) {
    throw std::runtime_error(path + ": larger than " + std::to_string(kMaxRecordBytes >> 20) +
                             " MiB, not an MPC record of this build");
  }
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::string line, word;
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + what);
  };
  auto next = [&]() -> std::istringstream {
    if (!std::getline(f, line)) fail("unexpected end of file");
    ++lineno;
    return std::istringstream(line);
  };
  auto count = [&](const char* key) {
    auto is = next();
    size_t n = 0;
    if (!(is >> word >> n) || word != key) fail(std::string("expected '") + key + " N'");
    return n;
  };
  int version = 0;
  {
    auto is = next();
    if (!(is >> word >> version) || word != "ecodrive-mpc-record" || version < 3 || version > 6)
      fail("not an ecodrive MPC record of versions 3 to 6: record it again with this build");
  }
  {
    auto is = next();
    std::string k[15];
    if (!(is >> k[0] >> h->grid >> k[1] >> h->horizon_steps >> k[2] >> h->dd_m >> k[3] >> h->tf_s >> k[4] >>
          h->v_max_mps >> k[5] >> h->yellow_decel_mps2 >> k[6] >> h->soc_start >> k[7] >> h->gamma >> k[8] >>
          h->accel_max_mps2 >> k[9] >> h->lookahead_steps >> k[10] >> h->lookahead_tf_s >> k[11] >> h->v_min_moving_mps) ||
        k[7] != "gamma" || k[8] != "accel_max" || k[9] != "lookahead_steps" || k[10] != "lookahead_tf" ||
        k[11] != "v_min_moving") {
      fail("bad grid line");
    }
    int corridor = 0;
    if (version >= 4 && (!(is >> k[12] >> corridor >> k[13] >> h->corridor_margin_s >> k[14] >>
                           h->soc_correction_efficiency) ||
                         k[12] != "corridor_dp" || k[13] != "corridor_margin" || k[14] != "soc_correction_efficiency")) {
      fail("bad grid line (corridor DP fields)");
    }
    if (version >= 5 && (!(is >> k[0] >> h->late_cost_per_s) || k[0] != "late_cost")) fail("bad grid line (late_cost)");
    h->corridor_dp = corridor != 0;
    const auto finite = [](float v) { return v == v && v - v == 0.0f; };  // neither NaN nor infinite
    if (h->horizon_steps < 1 || h->horizon_steps > 500 || h->lookahead_steps < 0 || h->lookahead_steps > 2000 ||
        !(h->dd_m >= 0.5f && h->dd_m <= 100.0f) || !(h->tf_s >= 1.0f && h->tf_s <= 3600.0f) ||
        !finite(h->v_max_mps) || !finite(h->yellow_decel_mps2) || !finite(h->soc_start) || !finite(h->gamma) ||
        !finite(h->accel_max_mps2) || !finite(h->lookahead_tf_s) || !finite(h->v_min_moving_mps) ||
        !finite(h->corridor_margin_s) || !finite(h->soc_correction_efficiency) || !finite(h->late_cost_per_s)) {
      fail("grid line: a value out of range (horizon_steps 1..500, dd 0.5..100 m, tf 1..3600 s, all finite)");
    }
  }
  {
    auto is = next();
    if (!(is >> word >> h->route.name >> h->route.length_m >> h->route.dd_m) || word != "route") fail("bad route line");
    // The route's stations are allocated next (mpc-replay builds the route): the runner's own bounds.
    const double stations = static_cast<double>(h->route.length_m) / h->route.dd_m + 1.0;
    if (!(h->route.dd_m >= 0.5f && h->route.dd_m <= 100.0f) || !(h->route.length_m >= h->route.dd_m) ||
        !(stations <= dp::kMaxRouteStations)) {
      char b[200];
      std::snprintf(b, sizeof b, "route line: length %g m at dd %g m (expected dd in [0.5, 100] m, length >= dd and "
                    "at most %g stations, length / dd + 1)", h->route.length_m, h->route.dd_m, dp::kMaxRouteStations);
      fail(b);
    }
  }
  for (size_t n = count("speed"), i = 0; i < n; ++i) {
    auto is = next();
    route::SpeedZone z{};
    if (!(is >> z.from_m >> z.v_max_mps >> z.v_min_mps)) fail("bad speed zone");
    h->route.speed.push_back(z);
  }
  for (size_t n = count("grade"), i = 0; i < n; ++i) {
    auto is = next();
    route::GradeZone z{};
    if (!(is >> z.from_m >> z.grade_rad)) fail("bad grade zone");
    h->route.grade.push_back(z);
  }
  for (size_t n = count("signals"), i = 0; i < n; ++i) {
    auto is = next();
    route::SignalSpec s{};
    if (!(is >> s.id >> s.position_m)) fail("bad signal");
    h->route.signals.push_back(s);
  }
  for (size_t n = count("stops"), i = 0; i < n; ++i) {
    auto is = next();
    float p = 0.0f;
    if (!(is >> p)) fail("bad stop sign");
    h->route.stop_signs_m.push_back(p);
  }
  std::vector<CorridorSolve> corridors;  // read since the last solve line
  bool ended = false;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (ended) fail("text after the end line");
    std::istringstream is(line);
    if (line.rfind("end ", 0) == 0) {
      long n = -1;
      if (!(is >> word >> n) || n != static_cast<long>(solves->size())) {
        fail("end line says " + std::to_string(n) + " solves, the record holds " + std::to_string(solves->size()));
      }
      ended = true;
      continue;
    }
    if (line.rfind("corridor ", 0) == 0) {
      CorridorSolve c;
      size_t nsig = 0;
      if (!(is >> word >> c.station >> c.t_s) || (version >= 5 && !(is >> c.arrival_deadline_s)) || !(is >> nsig)) {
        fail("bad corridor line");
      }
      for (size_t i = 0; i < nsig; ++i) {
        dp::CorridorSignal sig;
        size_t nw = 0;
        if (!(is >> sig.signal_id >> sig.known_until_s >> nw)) fail("bad corridor signal");
        for (size_t k = 0; k < nw; ++k) {
          route::GreenWindow w{};
          if (!(is >> w.start_s >> w.end_s)) fail("bad corridor green window");
          sig.green.push_back(w);
        }
        c.signals.push_back(std::move(sig));
      }
      corridors.push_back(std::move(c));
      continue;
    }
    Solve s;
    s.corridor_before = std::move(corridors);
    corridors.clear();
    size_t nsig = 0;
    int use_corridor = 1;
    if (!(is >> word >> s.in.station >> s.in.t_s >> s.in.v_mps >> s.in.soc) || word != "solve" ||
        (version >= 4 && !(is >> use_corridor)) || !(is >> s.in.spat.horizon_s >> nsig)) {
      fail("bad solve line");
    }
    s.in.use_corridor = use_corridor != 0;
    s.in.spat.t_now_s = s.in.t_s;
    for (size_t i = 0; i < nsig; ++i) {
      route::SignalForecast sig;
      size_t nw = 0;
      if (!(is >> sig.signal_id >> nw)) fail("bad signal forecast");
      for (size_t k = 0; k < nw; ++k) {
        route::GreenWindow w{};
        if (!(is >> w.start_s >> w.end_s)) fail("bad green window");
        sig.green.push_back(w);
      }
      s.in.spat.signals.push_back(sig);
    }
    int feasible = 0;
    if (!(is >> word >> s.status >> feasible >> s.t_eng_nm >> s.t_bsg_nm >> s.v_target_mps >> s.solve_ms) ||
        word != "->") {
      fail("bad solve result");
    }
    s.feasible = feasible != 0;
    solves->push_back(s);
  }
  if (version >= 6 && !ended) {
    fail("no end line after " + std::to_string(solves->size()) +
         " solves: the record was cut short (the run was killed or its disk was full)");
  }
}

}  // namespace eco::mpcrec
