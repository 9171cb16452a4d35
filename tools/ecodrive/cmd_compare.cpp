// `ecodrive compare`: baseline, glosa, eco-approach and dp-mpc (and, when asked, the oracle) on the same corridor,
// density and seed, one after the other (each its own SUMO run); prints the comparison table and writes it to
// DIR/compare.txt with --out, with each controller's gap to the oracle when it ran (oracle_gap.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"

#ifdef ECO_HAS_SUMO
#include <filesystem>
#include <memory>

#include "cosim/runner/interrupt.hpp"
#include "oracle_gap.hpp"
#include "output_dir.hpp"
#include "run_manifest.hpp"
#include "scenario_cli.hpp"
#endif

namespace eco::cli {

#ifdef ECO_HAS_SUMO
namespace {

namespace po = boost::program_options;

// --controllers as a list, each checked.
std::vector<std::string> parseControllers(const std::string& text) {
  std::vector<std::string> controllers;
  std::stringstream ss(text);
  for (std::string c; std::getline(ss, c, ',');) {
    if (c != "baseline" && c != "glosa" && c != "eco-approach" && c != "dp-mpc" && c != "oracle") {
      throw std::invalid_argument("--controllers: '" + c +
                                  "': expected baseline, glosa, eco-approach, dp-mpc or oracle");
    }
    controllers.push_back(c);
  }
  if (controllers.empty()) throw std::invalid_argument("--controllers: none given");
  return controllers;
}

// A budget taken from the baseline's trip needs the baseline run first.
void requireBaselineFirst(const std::vector<std::string>& controllers, const ScenarioText& text) {
  const auto base = std::find(controllers.begin(), controllers.end(), "baseline");
  const auto mpc = std::find(controllers.begin(), controllers.end(), "dp-mpc");
  if (mpc != controllers.end() && base > mpc) {
    throw std::invalid_argument("--trip-time-budget " + text.trip_time_budget +
                                ": --controllers must run baseline before dp-mpc (or give seconds or none)");
  }
}

// From here files change: one writer per folder (compare's own and each controller's), no stale files.
std::vector<std::unique_ptr<OutputLock>> claimOutputs(const std::string& out_dir,
                                                      const std::vector<std::string>& controllers) {
  std::vector<std::unique_ptr<OutputLock>> locks;
  if (out_dir.empty()) return locks;
  locks.push_back(std::make_unique<OutputLock>(out_dir, "compare"));
  for (const auto& c : controllers) {
    const std::filesystem::path dir = std::filesystem::path(out_dir) / c;
    locks.push_back(std::make_unique<OutputLock>(dir, "compare"));
    clearRunOutputs(dir);
  }
  removeOutput(std::filesystem::path(out_dir) / "compare.txt");
  return locks;
}

// dp-mpc's budget from the baseline's travel time, set on `mpc`; the note for the table's head.
std::string budgetFromBaseline(const std::vector<cosim::RunSummary>& runs, const TripTimeBudget& budget,
                               const ScenarioText& text, cosim::ScenarioConfig* mpc) {
  const auto base = std::find_if(runs.begin(), runs.end(), [](const cosim::RunSummary& r) {
    return r.controller == "baseline" && r.complete;
  });
  char b[160];
  if (base != runs.end()) {
    mpc->mpc.trip_time_budget_s = base->travel_time_s * (1.0 + budget.baseline_share);
    std::snprintf(b, sizeof b, "dp-mpc trip-time budget %.1f s (%s)", mpc->mpc.trip_time_budget_s,
                  text.trip_time_budget.c_str());
  } else {
    std::snprintf(b, sizeof b, "no trip-time budget (%s: the baseline run failed)", text.trip_time_budget.c_str());
    std::fprintf(stderr, "ecodrive compare: %s\n", b);
  }
  return b;
}

// The oracle's actuated-signal timings: --oracle-signal-log when given, else the signals.csv of this compare's
// dp-mpc run (the first pass) when it ran complete into --out, else none (the oracle then refuses a corridor with
// an actuated signal).
std::string oracleSignalLog(const cosim::ScenarioConfig& cfg, const std::vector<cosim::RunSummary>& runs) {
  if (!cfg.oracle_signal_log.empty() || cfg.out_dir.empty()) return cfg.oracle_signal_log;
  const bool mpc_ran = std::any_of(runs.begin(), runs.end(), [](const cosim::RunSummary& r) {
    return r.controller == "dp-mpc" && r.complete;
  });
  return mpc_ran ? (std::filesystem::path(cfg.out_dir) / "dp-mpc" / "signals.csv").string() : "";
}

// What the controllers' runs gave, in their order.
struct CompareRuns {
  std::vector<cosim::RunSummary> runs;
  bool failed = false;
  std::string budget_note;
};

// Each controller in turn; a failed run is kept as its error, a signal stops the ones not run yet.
CompareRuns runControllers(const std::vector<std::string>& controllers, const cosim::ScenarioConfig& cfg,
                           const ScenarioText& text, const TripTimeBudget& budget, const po::options_description& desc,
                           const po::variables_map& vm) {
  const bool budget_from_baseline = budget.from_baseline && cfg.mpc.corridor_dp;
  CompareRuns r;
  r.budget_note = cfg.mpc.trip_time_budget_s > 0.0 ? "trip-time budget " + text.trip_time_budget + " s"
                  : cfg.mpc.arrival_slack >= 0.0 && cfg.mpc.corridor_dp
                      ? "dp-mpc arrival target: the minimum-time trip + " +
                            std::to_string(static_cast<int>(std::lround(100.0 * cfg.mpc.arrival_slack))) + " %"
                  : cfg.mpc.reference_tolerance >= 0.0 && cfg.mpc.corridor_dp
                      ? "dp-mpc reference trip + " +
                            std::to_string(static_cast<int>(std::lround(100.0 * cfg.mpc.reference_tolerance))) + " %"
                      : "no trip-time budget";
  for (const auto& c : controllers) {
    cosim::ScenarioConfig one = cfg;
    one.controller = c;
    if (c == "dp-mpc" && budget_from_baseline) r.budget_note = budgetFromBaseline(r.runs, budget, text, &one);
    if (c == "oracle") one.oracle_signal_log = oracleSignalLog(cfg, r.runs);
    if (c != "oracle") one.oracle_signal_log.clear();
    if (!cfg.quiet) std::fprintf(stderr, "ecodrive compare: running %s ...\n", c.c_str());
    try {
      writeRunManifest(desc, vm, one);
      r.runs.push_back(cosim::runScenario(one));
    } catch (const cosim::ScenarioError& e) {
      std::fprintf(stderr, "ecodrive compare: error: %s\n", e.what());
      cosim::RunSummary s;
      s.controller = c;
      s.error = e.what();
      r.runs.push_back(s);
      r.failed = true;
      if (cosim::interruptSignal()) break;  // the controllers not run yet are not run
    }
  }
  return r;
}

// The table on stdout and, with --out, in DIR/compare.txt.
void reportTable(const cosim::ScenarioConfig& cfg, const CompareRuns& r, const std::string& controllers_text) {
  std::ostringstream head;
  head << "ecodrive compare: " << cfg.corridor << ", density " << cfg.density << ", seed " << cfg.seed
       << (cfg.strict ? ", strict" : "") << ", backend " << cfg.mpc.backend << ", grid " << cfg.mpc.grid << ", "
       << r.budget_note << "\n";
  const std::string table = head.str() + comparisonTable(r.runs);
  std::printf("%s", table.c_str());
  if (cfg.out_dir.empty()) return;
  const std::string path = cfg.out_dir + "/compare.txt";
  std::ofstream f(path);
  f << table;
  f.close();
  if (!f) throw std::runtime_error(path + ": write failed (disk full?)");
  std::printf("wrote %s/compare.txt and %s/{%s}/\n", cfg.out_dir.c_str(), cfg.out_dir.c_str(),
              controllers_text.c_str());
}

}  // namespace
#endif

int runCompare(const Args& args) {
#ifndef ECO_HAS_SUMO
  (void)args;
  throw std::runtime_error("this ecodrive was built without SUMO (cosim/ off): install sumo and rebuild");
#else
  cosim::ScenarioConfig cfg;
  ScenarioText text;
  std::string controllers_text;
  po::options_description desc("ecodrive compare options");
  desc.add_options()("help,h", "this help")(
      "controllers", po::value(&controllers_text)->default_value("baseline,glosa,eco-approach,dp-mpc"),
      "comma-separated controllers to run (also: oracle, the full-information optimum: minutes and GBs, after dp-mpc)");
  addScenarioOptions(desc, cfg, text);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive compare --corridor NAME|PATH.sumocfg [--density D] [--seed N] [--out DIR]\n"
              << desc << "\n";
    return 0;
  }
  po::notify(vm);
  const TripTimeBudget budget = finishScenarioConfig(cfg, text);
  const std::vector<std::string> controllers = parseControllers(controllers_text);
  if (budget.from_baseline && cfg.mpc.corridor_dp) requireBaselineFirst(controllers, text);
  const auto locks = claimOutputs(cfg.out_dir, controllers);
  cosim::installInterruptHandlers();
  const CompareRuns r = runControllers(controllers, cfg, text, budget, desc, vm);
  writeGapsToOracle(cfg.out_dir, r.runs);
  reportTable(cfg, r, controllers_text);
  if (const int sig = cosim::interruptSignal()) return 128 + sig;
  return r.failed ? 1 : 0;
#endif
}

}  // namespace eco::cli
