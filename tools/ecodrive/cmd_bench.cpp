// ecodrive bench: times the DP backends on the bench sequence of horizon problems (dp/problem_builder.hpp).
#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "dp/bench.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/time_stencil.hpp"
#include "dp/work_limits.hpp"
#include "mpc/dp_mpc.hpp"
#include "option_check.hpp"
#include "params/vehicle_config.hpp"

namespace eco::cli {

namespace po = boost::program_options;
using nlohmann::ordered_json;

namespace {

struct BenchOptions {
  std::string grid_text, backends_text, json_path, ini, cache_dir;
  int n_problems = 50;
  int batch = 0;
  bool route_run = false;
  bool full_tables = false;
};

// The options, checked; nothing when --help was asked for (and printed).
std::optional<BenchOptions> parseBenchOptions(const Args& args) {
  BenchOptions o;
  po::options_description desc("ecodrive bench: DP solve times on a realistic sequence of horizon problems");
  desc.add_options()("help,h", "this help")("grid", po::value(&o.grid_text)->default_value("paper"),
                                            "paper | coarse | NV,NSOC,NT,NTE,NTB")(
      "backend", po::value(&o.backends_text)->default_value("all"),
      "comma-separated list of cpu-serial, cpu-parallel, cuda, auto; all = every available backend")(
      "problems", po::value(&o.n_problems)->default_value(50), "horizon problems in the sequence (>= 1)")(
      "json", po::value(&o.json_path), "write the results as JSON to this file")(
      "config", po::value(&o.ini)->default_value(params::defaultVehicleIni()), "vehicle parameter file")(
      "cache-dir", po::value(&o.cache_dir), "route-DP cache directory (default $XDG_CACHE_HOME/ecodrive)")(
      "batch", po::value(&o.batch)->default_value(0),
      "also time batched solves of K independent problems per call (solves per second against K)")(
      "full-tables", po::bool_switch(&o.full_tables),
      "time solves that return the whole cost-to-go and control tables (default: the MPC's use, status and first "
      "command only, DpSolver::setKeepTables(false); only cuda downloads less)")(
      "route-run", po::bool_switch(&o.route_run),
      "also drive the whole bench route receding-horizon on each backend (no SUMO) and compare the runs");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return std::nullopt;
  }
  po::notify(vm);
  requireIntRange("--problems", o.n_problems, 1, 100000, "");
  requireIntRange("--batch", o.batch, 0, 4096, "(0: no batch run)");
  dp::checkHorizonWork(o.grid_text, dp::GridOptions{}.n_steps);
  return o;
}

// What the bench measured, for the table's summary lines and --json.
struct BenchResults {
  std::string machine;
  std::vector<dp::BenchStats> solves;
  std::vector<dp::BatchStats> batches;
  std::vector<mpc::RunResult> runs;  // one per backend, in the order given
  double load_before = 0.0, load_after = 0.0;
};

void printPreamble(const BenchOptions& o, const dp::GridSpec& grid, const dp::BenchScenario& sc,
                   const dp::WorkCount& w, const std::string& machine) {
  std::printf("grid %s\nmachine %s\n%d problems on route '%s' (%d stations, %zu signals, 1 stop sign)\n",
              dp::describe(grid).c_str(), machine.c_str(), o.n_problems, sc.route.name.c_str(), sc.route.stations(),
              sc.signals.size());
  std::printf(
      "work of one solve (middle problem): %.0f%% of the grid's nodes solved, %.3g (v,u) transitions (%.0f%% "
      "feasible), %.3g SoC evals (%.0f%% feasible), %.3g time-cell updates, %.3g MB J read, %.3g MB J/mu written\n",
      100.0 * w.nodes_solved_fraction, w.transitions, 100.0 * w.feasible_transitions / std::max(w.transitions, 1.0),
      w.soc_evals, 100.0 * w.feasible_soc / std::max(w.soc_evals, 1.0), w.cell_updates, w.bytes_read / 1e6,
      w.bytes_written / 1e6);
  std::printf("tables returned: %s\n",
              o.full_tables ? "all (--full-tables): every node solved"
                            : "status and first command only (the MPC's use: only the nodes the measured state can "
                              "reach are solved; --full-tables: all)");
  std::printf("cpu-parallel vector unit: %s (chosen at run time)\n", dp::stencilTarget());
}

// One row per backend, then the load average around them and each backend's speed-up over cpu-serial.
void timeSolves(const std::vector<std::unique_ptr<dp::DpSolver>>& solvers,
                const std::vector<dp::HorizonProblem>& problems, BenchResults* r) {
  std::printf("%-13s %7s %8s %10s %10s %12s %10s %10s %11s %11s %9s %11s\n", "backend", "solves", "feasible",
              "mean_ms", "median_ms", "var_ms2", "max_ms", "min_ms", "ns/eval", "evals/s", "speed-up", "cpu_med_ms");
  r->load_before = dp::loadAverage1();
  double serial_median_ms = 0.0;  // cpu-serial of this run, when it is listed first
  for (const auto& solver : solvers) {
    const dp::BenchStats st = dp::benchSolver(*solver, problems);
    r->solves.push_back(st);
    if (st.backend == dp::Backend::kCpuSerial) serial_median_ms = st.median_ms;
    char speedup[32] = "-";
    if (serial_median_ms > 0.0) std::snprintf(speedup, sizeof(speedup), "%.1fx", serial_median_ms / st.median_ms);
    std::printf("%-13s %7d %8d %10.2f %10.2f %12.3f %10.2f %10.2f %11.4f %11.3g %9s %11.2f\n",
                dp::toString(st.backend), st.solves, st.feasible, st.mean_ms, st.median_ms, st.var_ms2, st.max_ms,
                st.min_ms, st.ns_per_eval, st.evals_per_s, speedup, st.cpu_median_ms);
    std::fflush(stdout);
  }
  r->load_after = dp::loadAverage1();
  std::printf("load average (1 min) before %.2f, after %.2f\n", r->load_before, r->load_after);
  for (const dp::BenchStats& ref : r->solves) {
    if (ref.backend != dp::Backend::kCpuSerial) continue;
    for (const dp::BenchStats& st : r->solves) {
      if (st.backend == ref.backend) continue;
      std::printf("%s vs cpu-serial: %.1fx (median), %.1fx (mean)\n", dp::toString(st.backend),
                  ref.median_ms / st.median_ms, ref.mean_ms / st.mean_ms);
    }
  }
}

void timeBatches(const std::vector<std::unique_ptr<dp::DpSolver>>& solvers,
                 const std::vector<dp::HorizonProblem>& problems, const BenchOptions& o, BenchResults* r) {
  std::printf("%-13s %6s %6s %16s %14s %12s\n", "batched", "K", "calls", "median_ms/call", "max_ms/call", "solves/s");
  for (const auto& solver : solvers) {
    r->batches.push_back(dp::benchBatch(*solver, problems, o.batch, std::max(3, o.n_problems / o.batch)));
    const dp::BatchStats& b = r->batches.back();
    std::printf("%-13s %6d %6d %16.3f %14.3f %12.1f\n", dp::toString(b.backend), b.batch, b.calls,
                b.median_ms_per_call, b.max_ms_per_call, b.solves_per_s);
    std::fflush(stdout);
  }
}

bool sameTrajectory(const mpc::RunResult& a, const mpc::RunResult& b) {
  if (a.points.size() != b.points.size()) return false;
  for (size_t k = 0; k < a.points.size(); ++k) {
    if (a.points[k].v_mps != b.points[k].v_mps || a.points[k].soc != b.points[k].soc) return false;
  }
  return true;
}

// The whole bench route driven receding-horizon on each backend, each compared with the first.
void driveRoute(const std::vector<dp::Backend>& backends, const dp::BenchScenario& sc, const dp::GridSpec& grid,
                const model::VehicleParams& vp, const dp::DpSettings& settings, const dp::RouteValue& rv,
                BenchResults* r) {
  std::printf("%-13s %9s %8s %6s %8s %6s %11s %13s %12s\n", "route run", "fuel_g", "time_s", "stops", "soc_end",
              "red", "infeasible", "solve_mean_ms", "solve_max_ms");
  std::vector<mpc::RunResult>& runs = r->runs;
  for (dp::Backend b : backends) {
    runs.push_back(mpc::runRecedingHorizon(sc.route, sc.signals, grid, vp, settings, rv, sc.soc_start, b));
    const mpc::RunResult& run = runs.back();
    std::printf("%-13s %9.3f %8.2f %6d %8.4f %6d %11d %13.2f %12.2f\n", dp::toString(b), run.fuel_g,
                run.travel_time_s, run.stops, run.soc_end, run.red_violations, run.infeasible_steps,
                run.solve_ms_mean, run.solve_ms_max);
    std::fflush(stdout);
  }
  for (size_t i = 1; i < runs.size(); ++i) {
    std::printf("%s vs %s: fuel %+.4f %%, trajectory %s\n", dp::toString(backends[i]), dp::toString(backends[0]),
                100.0 * (runs[i].fuel_g - runs[0].fuel_g) / runs[0].fuel_g,
                sameTrajectory(runs[i], runs[0]) ? "identical" : "differs");
  }
}

ordered_json resultsJson(const BenchResults& r, const std::vector<dp::Backend>& backends) {
  ordered_json j;
  ordered_json& solves = j["backends"] = ordered_json::object();
  for (const dp::BenchStats& st : r.solves) {
    solves[dp::toString(st.backend)] = {
        {"solves", st.solves},           {"feasible", st.feasible},       {"mean_ms", st.mean_ms},
        {"median_ms", st.median_ms},     {"var_ms2", st.var_ms2},         {"max_ms", st.max_ms},
        {"min_ms", st.min_ms},           {"ns_per_eval", st.ns_per_eval}, {"evals_per_solve", st.evals_per_solve},
        {"evals_per_s", st.evals_per_s}, {"cpu_median_ms", st.cpu_median_ms}};
  }
  for (const dp::BatchStats& b : r.batches) {
    j["batch"][dp::toString(b.backend)] = {{"k", b.batch},
                                          {"calls", b.calls},
                                          {"median_ms_per_call", b.median_ms_per_call},
                                          {"max_ms_per_call", b.max_ms_per_call},
                                          {"solves_per_s", b.solves_per_s}};
  }
  for (size_t i = 0; i < r.runs.size(); ++i) {
    const mpc::RunResult& run = r.runs[i];
    j["route_run"][dp::toString(backends[i])] = {
        {"fuel_g", run.fuel_g},         {"travel_time_s", run.travel_time_s},
        {"stops", run.stops},           {"soc_end", run.soc_end},
        {"red_violations", run.red_violations}, {"infeasible_steps", run.infeasible_steps},
        {"solve_ms_mean", run.solve_ms_mean},   {"solve_ms_max", run.solve_ms_max}};
  }
  return j;
}

void writeJson(const std::string& path, const ordered_json& j) {
  std::ofstream js(path);
  if (!js) throw std::runtime_error("--json " + path + ": cannot open for writing");
  js << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  js.close();
  if (!js) throw std::runtime_error("--json " + path + ": write failed (disk full?)");
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int runBench(const Args& args) {
  const std::optional<BenchOptions> o = parseBenchOptions(args);
  if (!o) return 0;
  const model::VehicleParams vp = params::loadVehicle(o->ini);
  dp::GridOptions opt;
  opt.sizes = dp::parseGridSizes(o->grid_text);
  const dp::GridSpec grid = dp::makeGrid(opt, vp);
  const dp::DpSettings settings;
  const std::vector<dp::Backend> backends = dp::parseBackendList(o->backends_text);

  std::vector<std::unique_ptr<dp::DpSolver>> solvers;  // all built first: a missing backend fails before any work
  for (dp::Backend b : backends) {
    solvers.push_back(dp::makeSolver(b, grid, vp));
    solvers.back()->setKeepTables(o->full_tables);
  }

  const dp::BenchScenario sc = dp::makeBenchScenario(grid, vp);
  const dp::RouteValue rv = dp::loadOrSolveRouteDp(sc.route, grid, vp, settings, sc.soc_start, o->cache_dir);
  const std::vector<dp::HorizonProblem> problems = dp::makeBenchProblems(sc, rv, grid, settings, o->n_problems);
  BenchResults r;
  r.machine = dp::machineDescription();
  printPreamble(*o, grid, sc, dp::countWork(problems[problems.size() / 2], vp, !o->full_tables), r.machine);
  timeSolves(solvers, problems, &r);
  if (o->batch > 0) timeBatches(solvers, problems, *o, &r);
  if (o->route_run) driveRoute(backends, sc, grid, vp, settings, rv, &r);
  if (!o->json_path.empty()) {
    ordered_json j = resultsJson(r, backends);
    j["grid"] = dp::describe(grid);
    j["problems"] = o->n_problems;
    j["full_tables"] = o->full_tables;
    j["machine"] = r.machine;
    j["load_avg_1min"] = {r.load_before, r.load_after};
    writeJson(o->json_path, j);
  }
  return 0;
}

}  // namespace eco::cli
