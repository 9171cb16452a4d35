// `ecodrive pareto`: the fuel-time trade-off on one corridor, density and seed. dp-mpc over a range of time
// weights, eco-approach over its parameter grid and the baseline, as independent `ecodrive run` processes on
// the sweep's pool (resumable); then OUT/results.csv (one row per run), OUT/pareto.md (the saving at the
// baseline's travel time on dp-mpc's front, eco-approach's best point within the time share) and the plot
// OUT/pareto.png (tools/plot_pareto.py). The logic is in pareto.hpp.
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "pareto.hpp"
#include "sweep.hpp"
#include "sweep_runner.hpp"

namespace eco::cli {

namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

// The grid of docs/ECO_APPROACH.md.
constexpr const char* kDefaultEcoGrid = "range=150,300,500;min-speed=3,6;margin=0.5,2;accel=1,2;decel=1,2";

std::vector<pareto::Point> readPoints(const fs::path& out, const std::vector<sweep::RunKey>& keys,
                                      const std::vector<pareto::Variant>& vars) {
  const std::vector<sweep::RunResult> results = sweep::collectResults(out, keys);
  std::vector<pareto::Point> points;
  for (size_t k = 0; k < results.size(); ++k) {
    pareto::Point p;
    p.variant = vars[k];
    p.complete = results[k].complete();
    if (p.complete) {
      const sweep::FlatJson& j = *results[k].summary;
      p.fuel_g = j.number("fuel_corrected_g");
      p.time_s = j.number("travel_time_s");
      p.stops = static_cast<int>(j.number("stops"));
      p.red_light_violations = static_cast<int>(j.number("red_light_violations"));
      p.collisions = static_cast<int>(j.number("collisions"));
    }
    points.push_back(p);
  }
  return points;
}

std::string resultsCsv(const std::vector<pareto::Point>& points, const pareto::Point& base) {
  std::ostringstream o;
  o << "controller,label,param,complete,fuel_corrected_g,travel_time_s,saving_pct,travel_time_change_pct,stops,"
       "red_light_violations,collisions\n";
  char b[256];
  for (const auto& p : points) {
    o << sweep::csvCell(p.variant.controller) << "," << sweep::csvCell(p.variant.label) << ","
      << sweep::csvCell(p.variant.param) << ","
      << (p.complete ? "true" : "false");
    if (p.complete) {
      std::snprintf(b, sizeof b, ",%.3f,%.2f,%.2f,%+.2f,%d,%d,%d", p.fuel_g, p.time_s,
                    100.0 * (1.0 - p.fuel_g / base.fuel_g), 100.0 * (p.time_s / base.time_s - 1.0), p.stops,
                    p.red_light_violations, p.collisions);
      o << b;
    } else {
      o << ",,,,,,,";
    }
    o << "\n";
  }
  return o.str();
}

std::string summaryText(const std::vector<pareto::Point>& points, const pareto::Point& base, double share) {
  std::ostringstream o;
  char b[512];
  std::snprintf(b, sizeof b, "baseline: %.1f g SoC-corrected, %.1f s\n", base.fuel_g, base.time_s);
  o << b;
  const std::vector<pareto::Point> f = pareto::front(points, "dp-mpc");
  o << "dp-mpc front (gamma: fuel g, time s):";
  for (const auto& p : f) {
    std::snprintf(b, sizeof b, " [%s: %.1f g, %.1f s]", p.variant.param.c_str(), p.fuel_g, p.time_s);
    o << b;
  }
  o << "\n";
  const std::optional<double> at_base = pareto::fuelAtTime(f, base.time_s);
  if (at_base) {
    std::snprintf(b, sizeof b, "dp-mpc at the baseline's travel time (%.1f s, interpolated on its front): %.1f g, "
                  "saving %.1f %%\n", base.time_s, *at_base, 100.0 * (1.0 - *at_base / base.fuel_g));
  } else {
    std::snprintf(b, sizeof b, "dp-mpc at the baseline's travel time (%.1f s): not bracketed by its front; add "
                  "gammas\n", base.time_s);
  }
  o << b;
  const std::optional<pareto::Point> eco = pareto::bestWithin(points, "eco-approach", base.time_s * (1.0 + share));
  if (eco) {
    std::snprintf(b, sizeof b, "eco-approach best within +%.0f %% travel time: %s: %.1f g, saving %.1f %%, %.1f s "
                  "(%+.1f %%)\n", 100.0 * share, eco->variant.param.c_str(), eco->fuel_g,
                  100.0 * (1.0 - eco->fuel_g / base.fuel_g), eco->time_s, 100.0 * (eco->time_s / base.time_s - 1.0));
  } else {
    std::snprintf(b, sizeof b, "eco-approach: no point within +%.0f %% travel time\n", 100.0 * share);
  }
  o << b;
  return o.str();
}

// The `ecodrive run` options given to pareto, passed to every run; those it sets per run are refused. Without a
// --trip-time-budget of the user's the runs get none: the front is the time weights' own trade-off, not the
// reference trip's (run's default, docs/CONTROLLER.md "The time price").
std::vector<std::string> passThrough(const po::parsed_options& parsed) {
  std::vector<std::string> extra = po::collect_unrecognized(parsed.options, po::include_positional);
  static const std::set<std::string> owned = {"controller", "density", "seed", "out", "gamma"};
  bool budget_given = false;
  for (const auto& a : extra) {
    const std::string name = a.rfind("--", 0) == 0 ? a.substr(2, a.find('=') - 2) : "";
    if (owned.count(name) || name.rfind("eco-", 0) == 0) {
      throw std::invalid_argument("--" + name + ": pareto sets it for each run (use --gammas, --eco-grid, --density, "
                                  "--seed, --out)");
    }
    budget_given = budget_given || name == "trip-time-budget";
  }
  if (!budget_given) extra.insert(extra.end(), {"--trip-time-budget", "none"});
  return extra;
}

}  // namespace

int runPareto(const Args& args) {
  std::string corridor, density, gammas_text, grid_text, out_dir;
  int seed = 42;
  double share_pct = 5.0;
  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  int jobs = static_cast<int>(cores);
  po::options_description desc("ecodrive pareto options (any other option is passed to every `ecodrive run`)");
  desc.add_options()("help,h", "this help")("corridor", po::value(&corridor)->required(),
                                            "urban, mixed, smoke or PATH.sumocfg")(
      "density", po::value(&density)->default_value("none"), "none | light | medium | heavy")(
      "seed", po::value(&seed)->default_value(seed), "SUMO's seed")(
      "gammas", po::value(&gammas_text)->default_value("0.5,0.6,0.7,0.8,0.9"), "dp-mpc's time weights, comma-separated (\"\": no dp-mpc)")(
      "eco-grid", po::value(&grid_text)->default_value(kDefaultEcoGrid),
      "eco-approach's grid: NAME=V,V;... with NAME range | min-speed | margin | accel | decel (\"\": no eco-approach)")(
      "time-share", po::value(&share_pct)->default_value(share_pct),
      "eco-approach's tuned point: the least fuel within this much more travel time than the baseline [%]")(
      "out", po::value(&out_dir)->required(), "output folder: OUT/<label>/<density>/seed<S>/<controller>/")(
      "jobs,j", po::value(&jobs)->default_value(jobs), "runs at a time (default: the cores)");
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  const po::parsed_options parsed = po::command_line_parser(args).options(desc).style(style).allow_unregistered().run();
  po::variables_map vm;
  po::store(parsed, vm);
  if (vm.count("help")) {
    std::cout << "usage: ecodrive pareto --corridor C --out DIR [--density D] [--gammas LIST] [--eco-grid GRID] "
                 "[--jobs N] [any `ecodrive run` option]\n"
              << desc << "\nResumable: run the same command again to finish one that was stopped or had failures.\n";
    return 0;
  }
  po::notify(vm);
  const std::vector<std::string> extra = passThrough(parsed);
  if (jobs < 1) throw std::invalid_argument("--jobs " + std::to_string(jobs) + ": expected >= 1");
  if (!(share_pct >= 0.0)) throw std::invalid_argument("--time-share: expected >= 0 %");
  const std::vector<pareto::Variant> vars = pareto::variants(pareto::parseGammas(gammas_text),
                                                             pareto::parseEcoGrid(grid_text));
  std::vector<sweep::RunKey> keys;
  std::map<std::string, std::vector<std::string>> args_of;  // by label (each variant's folder)
  for (const auto& v : vars) {
    keys.push_back({corridor, v.label, density, seed, v.controller});
    args_of[v.label] = v.args;
  }
  const fs::path out = fs::absolute(out_dir);
  const sweep::FolderLock lock(out);
  sweep::PoolOptions pool;
  pool.out_dir = out;
  pool.extra_args = extra;
  pool.jobs = jobs;
  pool.run_args = [&](const sweep::RunKey& k) { return args_of.at(k.label); };
  if (!std::getenv("OMP_NUM_THREADS")) {
    pool.child_env.emplace_back("OMP_NUM_THREADS", std::to_string(std::max(1L, cores / jobs)));
  }
  const sweep::PoolOutcome res = sweep::runPool(keys, pool, stderr);
  if (res.interrupted_by) return 128 + res.interrupted_by;

  const std::vector<pareto::Point> points = readPoints(out, keys, vars);
  if (!points.front().complete || !(points.front().fuel_g > 0.0)) {
    throw std::runtime_error("the baseline run did not complete: " + sweep::logPath(out, keys.front()).string());
  }
  sweep::writeFileAtomically(out / "results.csv", resultsCsv(points, points.front()));
  std::ostringstream head;
  std::string run_opts;
  for (const auto& a : extra) run_opts += (run_opts.empty() ? "" : " ") + a;
  head << "ecodrive pareto: " << corridor << ", density " << density << ", seed " << seed << "; run options ["
       << run_opts << "]\n";
  const std::string text = head.str() + summaryText(points, points.front(), share_pct / 100.0);
  sweep::writeFileAtomically(out / "pareto.md", text);
  std::printf("%swrote %s/{results.csv,pareto.md}\n", text.c_str(), out.string().c_str());
  const int plot = runPlot({"pareto", out.string()});
  if (res.failed > 0) {
    std::fprintf(stderr, "ecodrive pareto: %d of %d runs failed (run the same command again to retry them):\n",
                 res.failed, res.total);
    for (const auto& f : res.failures) std::fprintf(stderr, "  %s\n", f.c_str());
    return 1;
  }
  return plot;
}

}  // namespace eco::cli
