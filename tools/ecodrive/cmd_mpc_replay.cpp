// `ecodrive mpc-replay`: solves the horizon problems of a recorded dp-mpc co-simulation (--record-mpc) again,
// on any backend, without SUMO, and reports the solve times and whether every command matches the record.
// This is how the CUDA backend is timed on the real co-simulation problem sequence on a GPU machine that has
// no SUMO: the co-simulation's wall time there is the recorded run's wall time minus its solve time plus the
// replayed solve time (the SUMO and plant part does not depend on the backend).
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dp/dp_solver.hpp"
#include "mpc/config.hpp"
#include "mpc/mpc_record.hpp"
#include "params/vehicle_config.hpp"

namespace eco::cli {

namespace {

struct ReplayOptions {
  std::string record, backend, ini = params::defaultVehicleIni(), cache_dir, json;
  int limit = 0;
};

// The options; nothing when --help was asked for (and printed).
std::optional<ReplayOptions> parseReplayOptions(const Args& args) {
  namespace po = boost::program_options;
  ReplayOptions o;
  po::options_description desc("ecodrive mpc-replay options");
  desc.add_options()("help,h", "this help")("record", po::value(&o.record)->required(),
                                            "the file --record-mpc wrote")(
      "backend", po::value(&o.backend)->default_value("auto"), "cpu-serial | cpu-parallel | cuda | auto")(
      "config", po::value(&o.ini), "vehicle parameter file (default config/vehicle.ini; must be the recorded run's)")(
      "cache-dir", po::value(&o.cache_dir), "route-DP cache directory")(
      "limit", po::value(&o.limit)->default_value(0), "replay only the first N solves (0: all)")(
      "json", po::value(&o.json), "write the results here");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive mpc-replay --record FILE [--backend B]\n" << desc << "\n";
    return std::nullopt;
  }
  po::notify(vm);
  return o;
}

// What the replay measured against the record.
struct ReplayTally {
  double corridor_ms = 0.0;
  int corridor_solves = 0;
  std::vector<double> solve_ms;
  int mismatches = 0;
  double recorded_ms_sum = 0.0, max_dv_target_mps = 0.0;
};

bool sameCommand(const mpc::MpcOutput& o, const mpcrec::Solve& s) {
  return static_cast<int>(o.status) == s.status && o.cmd.feasible == s.feasible && o.cmd.t_eng_nm == s.t_eng_nm &&
         o.cmd.t_bsg_nm == s.t_bsg_nm && o.v_target_mps == s.v_target_mps;
}

// Every recorded solve again, the corridor-DP solves before it first; the first five mismatches on stderr.
ReplayTally replaySolves(mpc::DpMpc& mpc, const std::vector<mpcrec::Solve>& solves, const mpcrec::Header& h,
                         const std::string& record) {
  ReplayTally t;
  for (const auto& s : solves) {
    for (const auto& c : s.corridor_before) {  // where the co-simulation solves it: the GPU with cuda, else the CPU
      if (!h.config.corridor_dp) {
        throw std::runtime_error(record + ": corridor lines in a record without the corridor DP");
      }
      t.corridor_ms += mpc.solveCorridor(c.station, c.t_s, c.signals, c.arrival_deadline_s, c.reference_arrival_s);
      ++t.corridor_solves;
    }
    const mpc::MpcOutput o = mpc.step(s.in);
    t.solve_ms.push_back(o.solve_ms);
    t.recorded_ms_sum += s.solve_ms;
    if (!sameCommand(o, s)) {
      if (t.mismatches < 5) {
        std::fprintf(stderr,
                     "mismatch at station %d t=%.2f: status %d/%d T_eng %.3f/%.3f T_bsg %.3f/%.3f v %.4f/%.4f\n",
                     s.in.station, s.in.t_s, static_cast<int>(o.status), s.status, o.cmd.t_eng_nm, s.t_eng_nm,
                     o.cmd.t_bsg_nm, s.t_bsg_nm, o.v_target_mps, s.v_target_mps);
      }
      ++t.mismatches;
    }
    const double dv_target_mps = std::fabs(o.v_target_mps - s.v_target_mps);
    t.max_dv_target_mps = std::max(t.max_dv_target_mps, dv_target_mps);
  }
  return t;
}

struct SolveStats {
  double mean = 0.0, var = 0.0, max = 0.0;
};

// Mean, variance and maximum of v[from..].
SolveStats solveStats(const std::vector<double>& v, size_t from) {
  SolveStats st;
  double s = 0, q = 0;
  for (size_t i = from; i < v.size(); ++i) {
    s += v[i];
    q += v[i] * v[i];
    st.max = std::max(st.max, v[i]);
  }
  const double n = static_cast<double>(v.size() - from);
  st.mean = n > 0 ? s / n : 0;
  st.var = n > 0 ? std::max(0.0, q / n - st.mean * st.mean) : 0;
  return st;
}

void printReport(const std::string& record, const mpcrec::Header& h, const char* backend, double setup_s,
                 const ReplayTally& t) {
  const size_t n = t.solve_ms.size();
  const SolveStats all = solveStats(t.solve_ms, 0), warm = solveStats(t.solve_ms, 1);
  std::printf("ecodrive mpc-replay: %s, %zu solves, grid %s, backend %s\n", record.c_str(), n,
              h.config.grid.c_str(), backend);
  std::printf("  MPC set-up (route DP as terminal cost: cache or solve): %.1f s\n", setup_s);
  if (h.config.corridor_dp) {
    std::printf("  corridor DP: %d solves, %.1f s (%s, not in the solve times)\n", t.corridor_solves,
                t.corridor_ms / 1000.0, std::string(backend) == "cuda" ? "GPU" : "CPU");
  }
  std::printf("  solve ms: mean %.2f  variance %.2f  max %.2f   (without the first: mean %.2f var %.2f max %.2f)\n",
              all.mean, all.var, all.max, warm.mean, warm.var, warm.max);
  std::printf("  recorded solve ms mean %.2f; total solve time here %.1f s vs recorded %.1f s\n",
              t.recorded_ms_sum / n, all.mean * n / 1000.0, t.recorded_ms_sum / 1000.0);
  std::printf("  commands identical to the record: %zu of %zu (max |dv_target| %.3g m/s)\n", n - t.mismatches, n,
              t.max_dv_target_mps);
}

void writeReplayJson(const std::string& path, const std::string& record, const char* backend, const ReplayTally& t) {
  const size_t n = t.solve_ms.size();
  const SolveStats all = solveStats(t.solve_ms, 0), warm = solveStats(t.solve_ms, 1);
  const nlohmann::ordered_json j = {
      {"record", record}, {"backend", backend}, {"solves", n}, {"solver_ms_mean", all.mean},
      {"solver_ms_var", all.var}, {"solver_ms_max", all.max}, {"solver_ms_mean_warm", warm.mean},
      {"solver_ms_max_warm", warm.max}, {"recorded_ms_mean", t.recorded_ms_sum / n}, {"mismatches", t.mismatches}};
  std::ofstream f(path);
  if (!f) throw std::runtime_error("--json " + path + ": cannot open for writing");
  f << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  f.close();
  if (!f) throw std::runtime_error("--json " + path + ": write failed (disk full?)");
}

}  // namespace

int runMpcReplay(const Args& args) {
  const std::optional<ReplayOptions> o = parseReplayOptions(args);
  if (!o) return 0;
  mpcrec::Header h;
  std::vector<mpcrec::Solve> solves;
  mpcrec::read(o->record, &h, &solves);
  if (solves.empty()) throw std::runtime_error(o->record + ": no solves recorded");
  if (o->limit < 0) throw std::invalid_argument("--limit: expected >= 0");
  if (o->limit > 0 && static_cast<size_t>(o->limit) < solves.size()) solves.resize(o->limit);
  const route::Route route = route::buildRoute(h.route);
  mpc::DpMpcConfig config = h.config;
  config.backend = o->backend;
  config.cache_dir = o->cache_dir;
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<mpc::DpMpc> built = mpc::makeDpMpc(config, route, h.context(params::loadVehicle(o->ini)));
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mpc::DpMpc& mpc = *built;
  const ReplayTally t = replaySolves(mpc, solves, h, o->record);
  printReport(o->record, h, dp::toString(mpc.backend()), setup_s, t);
  if (!o->json.empty()) writeReplayJson(o->json, o->record, dp::toString(mpc.backend()), t);
  return 0;
}

}  // namespace eco::cli
