// `ecodrive sweep`: the cross product corridors x densities x seeds x controllers as independent `ecodrive
// run` processes, resumable, then OUT/results.csv (one row per run) and the table by density and controller
// (OUT/table.md, OUT/table.csv, printed). Engines: local (N worker processes here, sweep_runner.hpp) and
// slurm (one job array, sweep_slurm.hpp); any other engine through --list (every run's command) or
// --shard I/N, then --collect OUT. Every run writes its manifest (run.json); a folder holds runs of one
// configuration (sweep_manifest.hpp). The logic is in sweep.hpp (pure) and the files named.
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "option_check.hpp"
#include "params/option_error.hpp"
#include "sweep.hpp"
#include "sweep_manifest.hpp"
#include "sweep_runner.hpp"
#include "sweep_slurm.hpp"

#ifdef ECO_HAS_SUMO
#include "run_manifest.hpp"
#endif

namespace eco::cli {

namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;

// `ecodrive run` options the sweep sets itself for every run; given as pass-through they would contradict it.
const std::set<std::string>& ownedRunOptions() {
  static const std::set<std::string> names = {"controller", "density", "seed", "out"};
  return names;
}

void checkValues(const std::vector<std::string>& items, const std::set<std::string>& allowed, const char* option) {
  for (const auto& v : items) {
    if (allowed.count(v)) continue;
    std::string expected;
    for (const auto& a : allowed) expected += (expected.empty() ? "" : ", ") + a;
    throw std::invalid_argument(std::string(option) + ": '" + v + "': expected one of " + expected);
  }
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// OUT/sweep_options.txt records the pass-through run options of the first sweep into OUT. Resuming with
// other options would mix runs of two configurations in one table, so it is refused.
void checkRunOptions(const fs::path& out_dir, const std::vector<std::string>& extra) {
  const fs::path p = out_dir / "sweep_options.txt";
  std::string now;
  for (const auto& a : extra) now += a + "\n";
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) {
    std::ifstream f(p);
    std::ostringstream ss;
    ss << f.rdbuf();
    if (ss.str() != now) {
      std::string before = ss.str(), after = now;
      std::replace(before.begin(), before.end(), '\n', ' ');
      std::replace(after.begin(), after.end(), '\n', ' ');
      throw std::invalid_argument(p.string() + ": this folder was swept with run options [ " + before + "], now [ " +
                                  after + "]: use another --out (or delete the folder)");
    }
    return;
  }
  sweep::writeFileAtomically(p, now);
}

// What the command line asks for, checked.
struct SweepCli {
  std::string corridors_text, densities_text, seeds_text, controllers_text, out_dir, backend, grid, runner;
  std::string engine = "local", shard_text, collect_dir;
  std::vector<std::string> slurm_args, extra;
  int jobs = 1, retries = 0;
  double poll_s = 10.0;
  bool list = false, dry_run = false, help = false;
  int shard_index = 0, shard_count = 0;  // --shard I/N: I in 1..N; 0 = no shard
};

// "I/N" with 1 <= I <= N; std::invalid_argument naming --shard otherwise.
void parseShard(SweepCli& c) {
  const auto slash = c.shard_text.find('/');
  const auto bad = [&]() {
    return std::invalid_argument("--shard " + c.shard_text + ": expected I/N with 1 <= I <= N (e.g. 2/4)");
  };
  if (slash == std::string::npos) throw bad();
  try {
    std::size_t ui = 0, un = 0;
    const std::string i = c.shard_text.substr(0, slash), n = c.shard_text.substr(slash + 1);
    c.shard_index = std::stoi(i, &ui);
    c.shard_count = std::stoi(n, &un);
    if (ui != i.size() || un != n.size()) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (c.shard_count < 1 || c.shard_index < 1 || c.shard_index > c.shard_count) throw bad();
}

void printHelp(const po::options_description& desc) {
  std::cout << "usage: ecodrive sweep --corridor C --out DIR [--densities LIST] [--seeds LIST] [--controllers LIST]\n"
               "                      [--engine local|slurm] [--jobs N] [--slurm-arg ARG]... [--dry-run]\n"
               "                      [--list] [--shard I/N] [--backend B] [--grid G] [any `ecodrive run` option]\n"
               "       ecodrive sweep --collect DIR\n"
            << desc << "\n"
            << "Resumable: run the same command again to finish a sweep that was stopped or had failures (with\n"
               "--engine slurm it submits only the runs not complete). Each run writes DIR/.../CONTROLLER/run.json\n"
               "(version, every option, seed, SUMO version, input hashes); a folder holds one configuration.\n";
}

po::options_description sweepOptions(SweepCli& c) {
  po::options_description desc("ecodrive sweep options (any other option is passed to every `ecodrive run`)");
  desc.add_options()("help,h", po::bool_switch(&c.help), "this help")(
      "corridor", po::value(&c.corridors_text), "corridors, comma-separated: urban, mixed, actuated, smoke or PATH.sumocfg")(
      "densities", po::value(&c.densities_text)->default_value("none,light,medium,heavy"), "comma-separated densities")(
      "seeds", po::value(&c.seeds_text)->default_value("1,2,3"), "SUMO seeds: 1,2,3 or ranges 1-5")(
      "controllers", po::value(&c.controllers_text)->default_value("baseline,glosa,dp-mpc"),
      "comma-separated controllers (include baseline for the savings)")(
      "out", po::value(&c.out_dir), "output folder: OUT/<corridor>/<density>/seed<S>/<controller>/")(
      "engine", po::value(&c.engine)->default_value(c.engine),
      "local: worker processes on this machine | slurm: one Slurm job array (sbatch), followed to the end")(
      "jobs,j", po::value(&c.jobs)->default_value(c.jobs), "local engine: runs at a time (default: the cores)")(
      "slurm-arg", po::value(&c.slurm_args)->composing(),
      "slurm engine: an sbatch option for the job, repeatable (--slurm-arg=--partition=short "
      "--slurm-arg=--time=01:00:00 --slurm-arg=--mem=4G --slurm-arg=--account=NAME)")(
      "dry-run", po::bool_switch(&c.dry_run), "slurm engine: write OUT/slurm/sweep.sbatch, submit nothing")(
      "slurm-poll-s", po::value(&c.poll_s)->default_value(c.poll_s), "slurm engine: seconds between squeue calls")(
      "retries", po::value(&c.retries)->default_value(c.retries),
      "slurm engine: resubmit failed runs this many times before reporting them")(
      "list", po::bool_switch(&c.list), "print one line per run, KEY<TAB>COMMAND (its full `ecodrive run`), run none")(
      "shard", po::value(&c.shard_text), "run only the I-th of N slices of the runs (I/N; runs i with i mod N = I-1)")(
      "collect", po::value(&c.collect_dir), "build DIR/results.csv and the table from the runs in DIR, run none")(
      "backend", po::value(&c.backend), "passed to every run: DP backend auto | cuda | cpu-parallel | cpu-serial")(
      "grid", po::value(&c.grid), "passed to every run: DP grid paper | coarse | NV,NSOC,NT,NTE,NTB");
  return desc;
}

// Checks the pass-through options and the engine's options; completes c.extra.
void checkSweepCli(SweepCli& c, const po::variables_map& vm) {
  for (const auto& a : c.extra) {
    if (a.rfind("--", 0) != 0) continue;
    const std::string name = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
    if (ownedRunOptions().count(name)) {
      throw std::invalid_argument("--" + name +
                                  ": the sweep sets it for each run (use --corridor, --densities, "
                                  "--seeds, --controllers, --out)");
    }
  }
  if (vm.count("backend")) c.extra.insert(c.extra.end(), {"--backend", c.backend});
  if (vm.count("grid")) c.extra.insert(c.extra.end(), {"--grid", c.grid});
  if (c.corridors_text.empty()) throw std::invalid_argument("--corridor: required (or --collect DIR)");
  if (c.out_dir.empty()) throw std::invalid_argument("--out: required (or --collect DIR)");
  requireIntRange("--jobs", c.jobs, 1, 1024, "");
  if (c.engine != "local" && c.engine != "slurm") {
    throw std::invalid_argument("--engine " + c.engine + ": expected local or slurm");
  }
  const bool slurm_only = !c.slurm_args.empty() || c.dry_run || !vm["slurm-poll-s"].defaulted() ||
                          !vm["retries"].defaulted();
  if (c.engine != "slurm" && slurm_only) {
    throw std::invalid_argument("--slurm-arg, --dry-run, --slurm-poll-s and --retries: only with --engine slurm");
  }
  for (const auto& a : c.slurm_args) sweep::checkSlurmArg(a);
  if (!(c.poll_s > 0.0)) throw std::invalid_argument("--slurm-poll-s: expected > 0 s");
  if (c.retries < 0) throw std::invalid_argument("--retries " + std::to_string(c.retries) + ": expected >= 0");
  if (!c.shard_text.empty()) parseShard(c);
  if (c.shard_count > 0 && c.engine == "slurm") {
    throw std::invalid_argument("--shard with --engine slurm: the job array already spreads the runs (one per task)");
  }
}

// Throws when the complete runs in OUT and the runs this sweep would start have other configurations.
void checkFolderConfiguration(const fs::path& out, const std::vector<sweep::RunKey>& runs,
                              const std::vector<std::string>& extra, bool predict) {
  std::vector<sweep::NamedManifest> ms;
#ifdef ECO_HAS_SUMO
  // What this binary's runs will write, once per corridor and density (the inputs differ by those alone).
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& k : runs) {
    if (!predict || !seen.insert({k.label, k.density}).second) continue;
    const std::vector<std::string> argv = sweep::childArgv(out, k, extra);
    try {
      ms.push_back({"this sweep's " + sweep::describe(k), k.label, k.density,
                    manifestOfRunArgs(Args(argv.begin() + 2, argv.end()))});
    } catch (const po::error& e) {
      throw std::invalid_argument("run options [" + joined(extra, " ") + "]: " + params::errorText(e) +
                                  " (options the sweep does not know are passed to every `ecodrive run`)");
    }
  }
#else
  (void)extra;
  (void)predict;
#endif
  for (const auto& k : runs) {
    if (sweep::runState(out, k) != sweep::RunState::kComplete) continue;
    const fs::path p = sweep::manifestPath(out, k);
    if (const auto m = sweep::readManifest(p)) ms.push_back({p.string(), k.label, k.density, *m});
  }
  sweep::checkOneConfiguration(ms);
}

// --collect DIR: results.csv and the table from what is there. Exit 1 when a run there is not complete or
// a run of the folder's plan is missing.
int collectFolder(const std::string& dir_text) {
  const fs::path dir = fs::absolute(dir_text);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument("--collect " + dir_text + ": not a folder");
  std::vector<sweep::RunKey> plan;
  if (const auto p = sweep::readPlan(dir)) plan = sweep::crossProduct(p->corridors, p->densities, p->seeds, p->controllers);
  const std::vector<sweep::RunKey> keys = sweep::runsInFolder(dir, plan);
  if (keys.empty()) throw std::runtime_error("--collect " + dir.string() + ": no runs in it (OUT/<corridor>/<density>/seed<S>/<controller>/)");
  const std::vector<sweep::RunResult> results = sweep::collectResults(dir, keys);
  std::vector<sweep::NamedManifest> ms;
  for (const auto& k : keys) {
    const fs::path p = sweep::manifestPath(dir, k);
    if (const auto m = sweep::readManifest(p)) ms.push_back({p.string(), k.label, k.density, *m});
  }
  sweep::checkOneConfiguration(ms);
  const std::string md = sweep::writeResultFiles(dir, results, "ecodrive sweep --collect " + dir.string());
  std::printf("%s\nwrote %s/{results.csv,table.md,table.csv}\n", md.c_str(), dir.string().c_str());
  int bad = 0;
  for (const auto& r : results) {
    if (r.complete()) continue;
    ++bad;
    std::fprintf(stderr, "  not complete: %s: %s\n", sweep::describe(r.key).c_str(),
                 sweep::failureDetail(dir, r.key).c_str());
  }
  const int missing = static_cast<int>(plan.size()) -
                      static_cast<int>(std::count_if(keys.begin(), keys.end(), [&](const sweep::RunKey& k) {
                        return std::any_of(plan.begin(), plan.end(), [&](const sweep::RunKey& p) {
                          return sweep::describe(p) == sweep::describe(k);
                        });
                      }));
  if (missing > 0) std::fprintf(stderr, "ecodrive sweep --collect: %d runs of the sweep's plan are not in %s\n", missing, dir.string().c_str());
  if (bad > 0) std::fprintf(stderr, "ecodrive sweep --collect: %d of %zu runs not complete\n", bad, keys.size());
  return (bad > 0 || missing > 0) ? 1 : 0;
}

// What an engine did, in the terms the command reports.
struct EngineOutcome {
  int total = 0, done = 0, failed = 0, interrupted_by = 0;
  std::vector<std::string> failures;
};

EngineOutcome runLocal(const SweepCli& c, const fs::path& out, const std::vector<sweep::RunKey>& runs) {
  sweep::PoolOptions pool;
  pool.out_dir = out;
  pool.extra_args = c.extra;
  pool.jobs = c.jobs;
  if (!c.runner.empty()) pool.runner_exe = fs::absolute(c.runner).string();
  // Each dp-mpc run with the cpu-parallel backend would otherwise start one OpenMP thread per core, and
  // `jobs` of them would fight over the cores; share them out unless the user chose.
  if (!std::getenv("OMP_NUM_THREADS")) {
    const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    pool.child_env.emplace_back("OMP_NUM_THREADS", std::to_string(std::max(1L, cores / c.jobs)));
  }
  const sweep::PoolOutcome r = sweep::runPool(runs, pool, stderr);
  return {r.total, r.skipped + r.succeeded, r.failed, r.interrupted_by, r.failures};
}

EngineOutcome runOnSlurm(const SweepCli& c, const fs::path& out, const std::vector<sweep::RunKey>& runs) {
  sweep::SlurmOptions o;
  o.out_dir = out;
  // The tasks run this very binary by its path (they start on other nodes, where /proc/self is theirs).
  o.runner_exe = c.runner.empty() ? fs::canonical("/proc/self/exe").string() : fs::absolute(c.runner).string();
  o.extra_args = c.extra;
  o.slurm_args = c.slurm_args;
  o.dry_run = c.dry_run;
  o.poll_s = c.poll_s;
  o.retries = c.retries;
  const sweep::SlurmOutcome r = sweep::runSlurm(runs, o, stderr);
  return {r.total, r.skipped + r.succeeded, r.failed, 0, r.failures};
}

int listRuns(const SweepCli& c, const std::vector<sweep::RunKey>& runs) {
  const fs::path out = fs::absolute(c.out_dir);
  const std::string exe = c.runner.empty() ? fs::canonical("/proc/self/exe").string() : fs::absolute(c.runner).string();
  for (const auto& k : runs) {
    std::printf("%s\t%s\n", sweep::describe(k).c_str(),
                sweep::shellCommand(sweep::runCommand(out, k, exe, c.extra)).c_str());
  }
  return 0;
}

// The results of a whole sweep (not of a shard: the others may still run), and the failures; the exit code.
int finish(const SweepCli& c, const fs::path& out, const std::vector<sweep::RunKey>& runs, const EngineOutcome& res) {
  if (c.shard_count > 0) {
    std::fprintf(stderr, "ecodrive sweep: shard %d/%d: %d of %d runs complete; `ecodrive sweep --collect %s` builds "
                 "results.csv once every shard is done\n", c.shard_index, c.shard_count, res.done, res.total,
                 out.string().c_str());
  } else {
    const std::vector<sweep::RunResult> results = sweep::collectResults(out, runs);
    checkFolderConfiguration(out, runs, c.extra, false);
    const std::string md = sweep::writeResultFiles(
        out, results,
        "ecodrive sweep: " + c.corridors_text + "; densities " + c.densities_text + "; seeds " + c.seeds_text +
            "; run options [" + joined(c.extra, " ") + "]");
    std::printf("%s\nwrote %s/{results.csv,table.md,table.csv}\n", md.c_str(), out.string().c_str());
  }
  if (res.failed == 0) return 0;
  std::fprintf(stderr, "ecodrive sweep: %d of %d runs failed (run the same command again to retry them):\n",
               res.failed, res.total);
  for (const auto& f : res.failures) std::fprintf(stderr, "  %s\n", f.c_str());
  return 1;
}

}  // namespace

int runSweep(const Args& args) {
  SweepCli c;
  c.jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  po::options_description desc = sweepOptions(c);
  po::options_description hidden;
  // Tests run the pool against a fake runner script instead of this binary (no SUMO needed).
  hidden.add_options()("runner-cmd", po::value(&c.runner), "executable run in place of this ecodrive");
  po::options_description all;
  all.add(desc).add(hidden);
  // No prefix guessing: --seed must not silently become --seeds, and unknown options pass through whole.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  const po::parsed_options parsed = po::command_line_parser(args).options(all).style(style).allow_unregistered().run();
  po::variables_map vm;
  po::store(parsed, vm);
  po::notify(vm);
  if (c.help) {
    printHelp(desc);
    return 0;
  }
  if (!c.collect_dir.empty()) {
    if (vm.count("corridor") || vm.count("out") || c.list || !c.shard_text.empty()) {
      throw std::invalid_argument("--collect DIR: takes no --corridor, --out, --list or --shard (it reads DIR)");
    }
    return collectFolder(c.collect_dir);
  }
  c.extra = po::collect_unrecognized(parsed.options, po::include_positional);
  checkSweepCli(c, vm);

  const std::vector<std::string> corridors = sweep::splitList(c.corridors_text, "--corridor");
  const std::vector<std::string> densities = sweep::splitList(c.densities_text, "--densities");
  checkValues(densities, {"none", "light", "medium", "heavy"}, "--densities");
  const std::vector<int> seeds = sweep::parseSeeds(c.seeds_text);
  const std::vector<std::string> controllers = sweep::splitList(c.controllers_text, "--controllers");
  checkValues(controllers, {"baseline", "glosa", "eco-approach", "dp-mpc"}, "--controllers");
  const std::vector<sweep::RunKey> all_runs = sweep::crossProduct(corridors, densities, seeds, controllers);
  std::vector<sweep::RunKey> runs;
  for (std::size_t i = 0; i < all_runs.size(); ++i) {
    if (c.shard_count == 0 || static_cast<int>(i % c.shard_count) == c.shard_index - 1) runs.push_back(all_runs[i]);
  }
  if (c.list) return listRuns(c, runs);

  const fs::path out = fs::absolute(c.out_dir);
  const std::string shard =
      c.shard_count ? std::to_string(c.shard_index) + "-of-" + std::to_string(c.shard_count) : std::string();
  const sweep::FolderLock lock(out, shard);
  checkRunOptions(out, c.extra);
  checkFolderConfiguration(out, runs, c.extra, c.runner.empty());
  sweep::writePlan(out, {corridors, densities, controllers, seeds});
  // The slurm engine keeps the runs' indices in the whole cross product (the array's task ids).
  const EngineOutcome res = c.engine == "slurm" ? runOnSlurm(c, out, all_runs) : runLocal(c, out, runs);
  if (res.interrupted_by) {
    std::fprintf(stderr,
                 "ecodrive sweep: interrupted; %d of %d runs complete. Run the same command again to finish (complete "
                 "runs are skipped).\n",
                 res.done, res.total);
    return 128 + res.interrupted_by;
  }
  if (c.engine == "slurm" && c.dry_run) return 0;
  return finish(c, out, runs, res);
}

}  // namespace eco::cli
