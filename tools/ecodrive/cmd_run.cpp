// `ecodrive run`: one co-simulation of one controller (baseline | glosa | dp-mpc) on a corridor, density
// and seed; prints the summary and writes DIR/CONTROLLER/{run.json,summary.json,trace.csv} with --out
// (run.json: the manifest, run_manifest.hpp).
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"

#ifdef ECO_HAS_SUMO
#include <filesystem>
#include <memory>

#include "cosim/runner/interrupt.hpp"
#include "output_dir.hpp"
#include "run_manifest.hpp"
#include "scenario_cli.hpp"
#endif

namespace eco::cli {

int runRun(const Args& args) {
#ifndef ECO_HAS_SUMO
  (void)args;
  throw std::runtime_error("this ecodrive was built without SUMO (cosim/ off): install sumo and rebuild");
#else
  namespace po = boost::program_options;
  cosim::ScenarioConfig cfg;
  ScenarioText text;
  po::options_description desc("ecodrive run options");
  desc.add_options()("help,h", "this help");
  addRunOptions(desc, cfg, text);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive run --corridor NAME|PATH.sumocfg --controller baseline|glosa|eco-approach|dp-mpc|oracle "
                 "[--density D] [--seed N] [--out DIR]\n"
              << desc << "\n";
    return 0;
  }
  po::notify(vm);
  if (finishScenarioConfig(cfg, text).from_baseline) {
    throw std::invalid_argument("--trip-time-budget " + text.trip_time_budget +
                                ": only `ecodrive compare` runs a baseline; give seconds (or none) to `ecodrive run`");
  }
  if (cfg.controller != "baseline" && cfg.controller != "glosa" && cfg.controller != "eco-approach" &&
      cfg.controller != "dp-mpc" && cfg.controller != "oracle") {
    throw std::invalid_argument("--controller " + cfg.controller +
                                ": expected baseline, glosa, eco-approach, dp-mpc or oracle");
  }
  // From here files change: one run per folder, and none of an earlier run's files left beside this one's.
  std::unique_ptr<OutputLock> lock;
  const std::filesystem::path dir = std::filesystem::path(cfg.out_dir) / cfg.controller;
  if (!cfg.out_dir.empty()) {
    lock = std::make_unique<OutputLock>(dir, "run");
    clearRunOutputs(dir);
  }
  cosim::installInterruptHandlers();
  writeRunManifest(desc, vm, cfg);
  cosim::RunSummary s;
  try {
    s = cosim::runScenario(cfg);
  } catch (const cosim::ScenarioError& e) {
    std::fprintf(stderr, "ecodrive run: error: %s\n", e.what());
    if (!cfg.out_dir.empty()) {
      if (std::filesystem::is_regular_file(dir / "summary.json")) {
        std::fprintf(stderr, "ecodrive run: kept %s/ (summary.json says complete: false)\n", dir.c_str());
      } else {
        std::fprintf(stderr, "ecodrive run: %s/summary.json could not be written\n", dir.c_str());
      }
    }
    const int sig = cosim::interruptSignal();
    return sig ? 128 + sig : 1;
  }
  std::printf("ecodrive run: %s on %s, density %s, seed %d%s\n", cfg.controller.c_str(), cfg.corridor.c_str(),
              cfg.density.c_str(), cfg.seed, cfg.strict ? ", strict" : "");
  std::printf("%s", comparisonTable({s}).c_str());
  if (!cfg.out_dir.empty())
    std::printf("wrote %s/%s/{run.json,summary.json,trace.csv}\n", cfg.out_dir.c_str(), cfg.controller.c_str());
  return 0;
#endif
}

}  // namespace eco::cli
