// ecodrive: entry point; dispatches to the subcommand named by the first argument.
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>

#include "commands.hpp"
#include "params/option_error.hpp"

namespace {

struct Command {
  int (*run)(const eco::cli::Args&);
  const char* summary;
};

const std::map<std::string, Command>& commands() {
  static const std::map<std::string, Command> table = {
      {"bench", {eco::cli::runBench, "time the DP backends on a sequence of horizon problems (ms, ns/eval)"}},
      {"compare", {eco::cli::runCompare, "baseline, glosa, eco-approach and dp-mpc on one corridor, density and seed: the table"}},
      {"mpc-replay", {eco::cli::runMpcReplay, "re-solve a recorded dp-mpc run's horizons on any backend (timing, equality)"}},
      {"run", {eco::cli::runRun, "one co-simulation: SUMO corridor + ego controller (baseline | glosa | eco-approach | dp-mpc | oracle)"}},
      {"cycle", {eco::cli::runCycle, "drive the plant over a speed-vs-time drive cycle (FTP-75, HWFET, ...)"}},
      {"sweep", {eco::cli::runSweep, "densities x seeds x controllers as parallel runs, resumable: results.csv, table"}},
      {"pareto", {eco::cli::runPareto, "fuel vs travel time: dp-mpc over gammas, eco-approach over its grid, baseline"}},
      {"plot", {eco::cli::runPlot, "PNG plots of a compare folder (compare, time-distance) or a sweep (sweep)"}},
  };
  return table;
}

void printUsage() {
  std::printf("usage: ecodrive <command> [options]   (ecodrive <command> --help for its options)\n\ncommands:\n");
  for (const auto& [name, cmd] : commands()) std::printf("  %-10s %s\n", name.c_str(), cmd.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    printUsage();
    return argc < 2 ? 2 : 0;
  }
  const auto it = commands().find(argv[1]);
  if (it == commands().end()) {
    std::fprintf(stderr, "ecodrive: unknown command '%s'\n", argv[1]);
    printUsage();
    return 2;
  }
  try {
    return it->second.run(eco::cli::Args(argv + 2, argv + argc));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ecodrive %s: error: %s\n", argv[1], eco::params::errorText(e).c_str());
    return 1;
  }
}
