#include "mpc/mpc_record.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dp/work_limits.hpp"

namespace eco::mpcrec {

mpc::DpMpcContext Header::context(const model::VehicleParams& vehicle) const {
  mpc::DpMpcContext c;
  c.vehicle = vehicle;
  c.soc_start = soc_start;
  c.soc_correction_efficiency = soc_correction_efficiency;
  c.v_max_mps = v_max_mps;
  c.v_min_moving_mps = v_min_moving_mps;
  return c;
}

namespace {

// The grid line: the MPC's options as the DP used them (float).
void writeGridLine(std::ostream& o, const Header& h) {
  const mpc::DpMpcConfig& c = h.config;
  const auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  char b[512];
  std::snprintf(b, sizeof b,
                "grid %s horizon_steps %d dd %.9g tf %.9g v_max %.9g yellow_decel %.9g soc_start %.9g gamma %.9g "
                "accel_max %.9g lookahead_steps %d lookahead_tf %.9g v_min_moving %.9g corridor_dp %d "
                "corridor_margin %.9g soc_correction_efficiency %.9g late_cost %.9g pace_cost %.9g\n",
                c.grid.c_str(), c.horizon_steps, f(c.dd_m), f(c.tf_s), h.v_max_mps, f(c.filter_decel_mps2), h.soc_start,
                f(c.gamma), f(c.accel_max_mps2), c.lookahead_steps, f(c.lookahead_tf_s), h.v_min_moving_mps,
                c.corridor_dp ? 1 : 0, f(c.corridor_margin_s), h.soc_correction_efficiency, f(c.late_cost_per_s),
                f(c.pace_cost_per_s));
  o << b;
}

}  // namespace

void writeHeader(std::ostream& o, const Header& h) {
  char b[160];
  o << "ecodrive-mpc-record 9\n";
  writeGridLine(o, h);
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

void writeCorridor(std::ostream& o, const CorridorSolve& c) {
  char b[128];
  std::snprintf(b, sizeof b, "corridor %d %.17g %.17g %.17g %zu", c.station, c.t_s, c.arrival_deadline_s,
                c.reference_arrival_s, c.signals.size());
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

void writeSolve(std::ostream& o, const Solve& s) {
  char b[512];
  std::snprintf(b, sizeof b, "solve %d %.17g %.9g %.9g %d %.17g %zu", s.in.station, s.in.t_s, s.in.v_mps, s.in.soc,
                s.in.use_corridor ? 1 : 0, s.in.spat.horizon_s, s.in.spat.signals.size());
  o << b;
  const mpc::MpcInput::Leader& l = s.in.leader;
  std::snprintf(b, sizeof b, l.present ? " leader 1 %.17g %.17g %.17g %.17g %.17g" : " leader 0", l.ahead_m, l.gap_m,
                l.speed_mps, l.accel_mps2, l.release_s);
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

void writeEnd(std::ostream& o, long n_solves) { o << "end " << n_solves << "\n"; }

namespace {

// The record's lines, counted, with errors naming the file and the line.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), f_(path) {
    if (!f_) throw std::runtime_error(path + ": cannot open");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(lineno_) + ": " + what);
  }
  // The next line; the end of the file is an error.
  std::istringstream next() {
    if (!more()) fail("unexpected end of file");
    return std::istringstream(line_);
  }
  // The next line into line(); false at the end of the file.
  bool more() {
    if (!std::getline(f_, line_)) return false;
    ++lineno_;
    return true;
  }
  const std::string& line() const { return line_; }
  // A "KEY N" line's N.
  size_t count(const char* key) {
    auto is = next();
    std::string word;
    size_t n = 0;
    if (!(is >> word >> n) || word != key) fail(std::string("expected '") + key + " N'");
    return n;
  }

 private:
  std::string path_;
  std::ifstream f_;
  std::string line_;
  int lineno_ = 0;
};

void checkFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": not a regular file (expected an MPC record written by --record-mpc)");
  }
  if (std::filesystem::file_size(path, ec) > kMaxRecordBytes) {
    throw std::runtime_error(path + ": larger than " + std::to_string(kMaxRecordBytes >> 20) +
                             " MiB, not an MPC record of this build");
  }
}

int readVersion(LineReader& r) {
  auto is = r.next();
  std::string word;
  int version = 0;
  if (!(is >> word >> version) || word != "ecodrive-mpc-record" || version < 3 || version > 9)
    r.fail("not an ecodrive MPC record of versions 3 to 9: record it again with this build");
  return version;
}

bool finite(double v) { return v == v && v - v == 0.0; }  // neither NaN nor infinite

// The grid line's fields into h; its options are checked as the command line's are.
void readGridLine(LineReader& r, int version, Header* h) {
  auto is = r.next();
  mpc::DpMpcConfig& c = h->config;
  c.gamma_auto = false;  // a record holds the gamma its run used
  std::string k[15];
  if (!(is >> k[0] >> c.grid >> k[1] >> c.horizon_steps >> k[2] >> c.dd_m >> k[3] >> c.tf_s >> k[4] >>
        h->v_max_mps >> k[5] >> c.filter_decel_mps2 >> k[6] >> h->soc_start >> k[7] >> c.gamma >> k[8] >>
        c.accel_max_mps2 >> k[9] >> c.lookahead_steps >> k[10] >> c.lookahead_tf_s >> k[11] >> h->v_min_moving_mps) ||
      k[7] != "gamma" || k[8] != "accel_max" || k[9] != "lookahead_steps" || k[10] != "lookahead_tf" ||
      k[11] != "v_min_moving") {
    r.fail("bad grid line");
  }
  int corridor = 0;
  if (version >= 4 && (!(is >> k[12] >> corridor >> k[13] >> c.corridor_margin_s >> k[14] >>
                         h->soc_correction_efficiency) ||
                       k[12] != "corridor_dp" || k[13] != "corridor_margin" || k[14] != "soc_correction_efficiency")) {
    r.fail("bad grid line (corridor DP fields)");
  }
  if (version >= 5 && (!(is >> k[0] >> c.late_cost_per_s) || k[0] != "late_cost")) r.fail("bad grid line (late_cost)");
  c.pace_cost_per_s = 0.0;  // recorded before the pace cost existed: none
  if (version >= 8 && (!(is >> k[0] >> c.pace_cost_per_s) || k[0] != "pace_cost")) r.fail("bad grid line (pace_cost)");
  c.corridor_dp = corridor != 0;
  if (!finite(h->v_max_mps) || !finite(h->soc_start) || !finite(h->v_min_moving_mps) ||
      !finite(h->soc_correction_efficiency)) {
    r.fail("grid line: v_max, soc_start, v_min_moving and soc_correction_efficiency must be finite");
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("grid line: ") + e.what());
  }
}

// The route line and its speed, grade, signal and stop-sign tables.
void readRoute(LineReader& r, route::RouteSpec* route) {
  {
    auto is = r.next();
    std::string word;
    if (!(is >> word >> route->name >> route->length_m >> route->dd_m) || word != "route") r.fail("bad route line");
    // The route's stations are allocated next (mpc-replay builds the route): the runner's own bounds.
    const double stations = static_cast<double>(route->length_m) / route->dd_m + 1.0;
    if (!(route->dd_m >= 0.5f && route->dd_m <= 100.0f) || !(route->length_m >= route->dd_m) ||
        !(stations <= dp::kMaxRouteStations)) {
      char b[200];
      std::snprintf(b, sizeof b, "route line: length %g m at dd %g m (expected dd in [0.5, 100] m, length >= dd and "
                    "at most %g stations, length / dd + 1)", route->length_m, route->dd_m, dp::kMaxRouteStations);
      r.fail(b);
    }
  }
  for (size_t n = r.count("speed"), i = 0; i < n; ++i) {
    auto is = r.next();
    route::SpeedZone z{};
    if (!(is >> z.from_m >> z.v_max_mps >> z.v_min_mps)) r.fail("bad speed zone");
    route->speed.push_back(z);
  }
  for (size_t n = r.count("grade"), i = 0; i < n; ++i) {
    auto is = r.next();
    route::GradeZone z{};
    if (!(is >> z.from_m >> z.grade_rad)) r.fail("bad grade zone");
    route->grade.push_back(z);
  }
  for (size_t n = r.count("signals"), i = 0; i < n; ++i) {
    auto is = r.next();
    route::SignalSpec s{};
    if (!(is >> s.id >> s.position_m)) r.fail("bad signal");
    route->signals.push_back(s);
  }
  for (size_t n = r.count("stops"), i = 0; i < n; ++i) {
    auto is = r.next();
    float p = 0.0f;
    if (!(is >> p)) r.fail("bad stop sign");
    route->stop_signs_m.push_back(p);
  }
}

// n green windows "start end" into *green; false when one is missing.
bool readWindows(std::istringstream& is, size_t n, std::vector<route::GreenWindow>* green) {
  for (size_t k = 0; k < n; ++k) {
    route::GreenWindow w{};
    if (!(is >> w.start_s >> w.end_s)) return false;
    green->push_back(w);
  }
  return true;
}

CorridorSolve readCorridorLine(LineReader& r, std::istringstream& is, int version) {
  CorridorSolve c;
  std::string word;
  size_t nsig = 0;
  if (!(is >> word >> c.station >> c.t_s) || (version >= 5 && !(is >> c.arrival_deadline_s)) ||
      (version >= 9 && !(is >> c.reference_arrival_s)) || !(is >> nsig)) {
    r.fail("bad corridor line");
  }
  for (size_t i = 0; i < nsig; ++i) {
    dp::CorridorSignal sig;
    size_t nw = 0;
    if (!(is >> sig.signal_id >> sig.known_until_s >> nw)) r.fail("bad corridor signal");
    if (!readWindows(is, nw, &sig.green)) r.fail("bad corridor green window");
    c.signals.push_back(std::move(sig));
  }
  return c;
}

// Format 7: "leader 0", or "leader 1 <ahead_m> <gap_m> <speed_mps> <accel_mps2> <release_s>".
void readLeader(LineReader& r, std::istringstream& is, mpc::MpcInput::Leader* l) {
  std::string word;
  int present = 0;
  if (!(is >> word >> present) || word != "leader") r.fail("bad solve line (leader)");
  l->present = present != 0;
  if (l->present && !(is >> l->ahead_m >> l->gap_m >> l->speed_mps >> l->accel_mps2 >> l->release_s)) {
    r.fail("bad solve line (leader state)");
  }
}

Solve readSolveLine(LineReader& r, std::istringstream& is, int version) {
  Solve s;
  std::string word;
  size_t nsig = 0;
  int use_corridor = 1;
  if (!(is >> word >> s.in.station >> s.in.t_s >> s.in.v_mps >> s.in.soc) || word != "solve" ||
      (version >= 4 && !(is >> use_corridor)) || !(is >> s.in.spat.horizon_s >> nsig)) {
    r.fail("bad solve line");
  }
  s.in.use_corridor = use_corridor != 0;
  s.in.spat.t_now_s = s.in.t_s;
  if (version >= 7) readLeader(r, is, &s.in.leader);
  for (size_t i = 0; i < nsig; ++i) {
    route::SignalForecast sig;
    size_t nw = 0;
    if (!(is >> sig.signal_id >> nw)) r.fail("bad signal forecast");
    if (!readWindows(is, nw, &sig.green)) r.fail("bad green window");
    s.in.spat.signals.push_back(sig);
  }
  int feasible = 0;
  if (!(is >> word >> s.status >> feasible >> s.t_eng_nm >> s.t_bsg_nm >> s.v_target_mps >> s.solve_ms) ||
      word != "->") {
    r.fail("bad solve result");
  }
  s.feasible = feasible != 0;
  return s;
}

// The corridor, solve and end lines after the header.
void readBody(LineReader& r, int version, std::vector<Solve>* solves) {
  std::vector<CorridorSolve> corridors;  // read since the last solve line
  bool ended = false;
  while (r.more()) {
    const std::string& line = r.line();
    if (line.empty()) continue;
    if (ended) r.fail("text after the end line");
    std::istringstream is(line);
    if (line.rfind("end ", 0) == 0) {
      std::string word;
      long n = -1;
      if (!(is >> word >> n) || n != static_cast<long>(solves->size())) {
        r.fail("end line says " + std::to_string(n) + " solves, the record holds " + std::to_string(solves->size()));
      }
      ended = true;
    } else if (line.rfind("corridor ", 0) == 0) {
      corridors.push_back(readCorridorLine(r, is, version));
    } else {
      solves->push_back(readSolveLine(r, is, version));
      solves->back().corridor_before = std::move(corridors);
      corridors.clear();
    }
  }
  if (version >= 6 && !ended) {
    r.fail("no end line after " + std::to_string(solves->size()) +
           " solves: the record was cut short (the run was killed or its disk was full)");
  }
}

}  // namespace

void read(const std::string& path, Header* h, std::vector<Solve>* solves) {
  checkFile(path);
  LineReader r(path);
  const int version = readVersion(r);
  readGridLine(r, version, h);
  readRoute(r, &h->route);
  readBody(r, version, solves);
}

}  // namespace eco::mpcrec
