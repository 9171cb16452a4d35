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
#include <string>
#include <vector>

#include "commands.hpp"
#include "dp/dp_solver.hpp"
#include "mpc/config.hpp"
#include "mpc/mpc_record.hpp"
#include "params/vehicle_config.hpp"

namespace eco::cli {

int runMpcReplay(const Args& args) {
  namespace po = boost::program_options;
  std::string record, backend, ini = params::defaultVehicleIni(), cache_dir, json;
  int limit = 0;
  po::options_description desc("ecodrive mpc-replay options");
  desc.add_options()("help,h", "this help")("record", po::value(&record)->required(), "the file --record-mpc wrote")(
      "backend", po::value(&backend)->default_value("auto"), "cpu-serial | cpu-parallel | cuda | auto")(
      "config", po::value(&ini), "vehicle parameter file (default config/vehicle.ini; must be the recorded run's)")(
      "cache-dir", po::value(&cache_dir), "route-DP cache directory")("limit", po::value(&limit)->default_value(0),
                                                                      "replay only the first N solves (0: all)")(
      "json", po::value(&json), "write the results here");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive mpc-replay --record FILE [--backend B]\n" << desc << "\n";
    return 0;
  }
  po::notify(vm);
  mpcrec::Header h;
  std::vector<mpcrec::Solve> solves;
  mpcrec::read(record, &h, &solves);
  if (solves.empty()) throw std::runtime_error(record + ": no solves recorded");
  if (limit < 0) throw std::invalid_argument("--limit: expected >= 0");
  if (limit > 0 && static_cast<size_t>(limit) < solves.size()) solves.resize(limit);
  const route::Route route = route::buildRoute(h.route);
  mpc::DpMpcConfig config = h.config;
  config.backend = backend;
  config.cache_dir = cache_dir;
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<mpc::DpMpc> built = mpc::makeDpMpc(config, route, h.context(params::loadVehicle(ini)));
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mpc::DpMpc& mpc = *built;
  double corridor_ms = 0.0;
  int corridor_solves = 0;
  std::vector<double> ms;
  int mismatches = 0;
  double rec_sum = 0.0, max_dt = 0.0;
  for (const auto& s : solves) {
    for (const auto& c : s.corridor_before) {  // on the CPU, as in the co-simulation
      if (!h.config.corridor_dp) throw std::runtime_error(record + ": corridor lines in a record without the corridor DP");
      corridor_ms += mpc.solveCorridor(c.station, c.t_s, c.signals, c.arrival_deadline_s);
      ++corridor_solves;
    }
    const mpc::MpcOutput o = mpc.step(s.in);
    ms.push_back(o.solve_ms);
    rec_sum += s.solve_ms;
    const bool same = static_cast<int>(o.status) == s.status && o.cmd.feasible == s.feasible &&
                      o.cmd.t_eng_nm == s.t_eng_nm && o.cmd.t_bsg_nm == s.t_bsg_nm && o.v_target_mps == s.v_target_mps;
    if (!same) {
      if (mismatches < 5) {
        std::fprintf(stderr,
                     "mismatch at station %d t=%.2f: status %d/%d T_eng %.3f/%.3f T_bsg %.3f/%.3f v %.4f/%.4f\n",
                     s.in.station, s.in.t_s, static_cast<int>(o.status), s.status, o.cmd.t_eng_nm, s.t_eng_nm,
                     o.cmd.t_bsg_nm, s.t_bsg_nm, o.v_target_mps, s.v_target_mps);
      }
      ++mismatches;
    }
    max_dt = std::max(max_dt, static_cast<double>(std::fabs(o.v_target_mps - s.v_target_mps)));
  }
  auto stats = [](const std::vector<double>& v, size_t from, double* mean, double* var, double* mx) {
    double s = 0, q = 0;
    *mx = 0;
    for (size_t i = from; i < v.size(); ++i) {
      s += v[i];
      q += v[i] * v[i];
      *mx = std::max(*mx, v[i]);
    }
    const double n = static_cast<double>(v.size() - from);
    *mean = n > 0 ? s / n : 0;
    *var = n > 0 ? std::max(0.0, q / n - *mean * *mean) : 0;
  };
  double mean, var, mx, mean1, var1, mx1;
  stats(ms, 0, &mean, &var, &mx);
  stats(ms, 1, &mean1, &var1, &mx1);
  std::printf("ecodrive mpc-replay: %s, %zu solves, grid %s, backend %s\n", record.c_str(), solves.size(),
              h.config.grid.c_str(), dp::toString(mpc.backend()));
  std::printf("  MPC set-up (route DP as terminal cost: cache or solve): %.1f s\n", setup_s);
  if (h.config.corridor_dp) std::printf("  corridor DP: %d solves, %.1f s (CPU, not in the solve times)\n", corridor_solves, corridor_ms / 1000.0);
  std::printf("  solve ms: mean %.2f  variance %.2f  max %.2f   (without the first: mean %.2f var %.2f max %.2f)\n",
              mean, var, mx, mean1, var1, mx1);
  std::printf("  recorded solve ms mean %.2f; total solve time here %.1f s vs recorded %.1f s\n",
              rec_sum / solves.size(), mean * solves.size() / 1000.0, rec_sum / 1000.0);
  std::printf("  commands identical to the record: %zu of %zu (max |dv_target| %.3g m/s)\n", solves.size() - mismatches,
              solves.size(), max_dt);
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"record\": \"" << record << "\", \"backend\": \"" << dp::toString(mpc.backend())
      << "\", \"solves\": " << solves.size() << ", \"solver_ms_mean\": " << mean << ", \"solver_ms_var\": " << var
      << ", \"solver_ms_max\": " << mx << ", \"solver_ms_mean_warm\": " << mean1 << ", \"solver_ms_max_warm\": " << mx1
      << ", \"recorded_ms_mean\": " << rec_sum / solves.size() << ", \"mismatches\": " << mismatches << "}\n";
  }
  return 0;
}

}  // namespace eco::cli
