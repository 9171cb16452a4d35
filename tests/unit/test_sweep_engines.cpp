// `ecodrive sweep`'s engines and folder checks, the pure parts: the Slurm job script and its --array list,
// shell quoting, the runs a --collect finds, and the one-configuration rule of the runs' manifests
// (tools/ecodrive/sweep_slurm.hpp, sweep_manifest.hpp, sweep.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "sweep.hpp"
#include "sweep_manifest.hpp"
#include "sweep_slurm.hpp"
#include "../error_of.hpp"

namespace fs = std::filesystem;
using namespace eco::sweep;
using nlohmann::json;

namespace {

using eco::test::errorOf;

json manifest(const std::string& grid, const std::string& net_sha, int seed) {
  return json{{"format", "ecodrive-run-manifest/1"},
              {"ecodrive_version", "v1"},
              {"sumo_version", "SUMO 1.15.0"},
              {"seed", seed},
              {"options", {{"grid", grid}, {"seed", seed}, {"out", "/o/" + std::to_string(seed)}}},
              {"inputs",
               {{"net", json::array({{{"path", "/a/smoke.net.xml"}, {"sha256", net_sha}}})},
                {"vehicle_ini", {{"path", "/a/vehicle.ini"}, {"sha256", "ini1"}}}}}};
}

}  // namespace

TEST(SweepSlurm, ArrayRangesJoinRuns) {
  EXPECT_EQ(arrayRanges({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(arrayRanges({3}), "3");
  EXPECT_EQ(arrayRanges({}), "");
}

TEST(SweepSlurm, ShellQuoteKeepsPlainWordsAndQuotesTheRest) {
  EXPECT_EQ(shellQuote("--grid=coarse"), "--grid=coarse");
  EXPECT_EQ(shellQuote("/a/b.sumocfg"), "/a/b.sumocfg");
  EXPECT_EQ(shellQuote("E1 E2"), "'E1 E2'");
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(shellQuote(""), "''");
  EXPECT_EQ(shellQuote("$HOME"), "'$HOME'");
}

TEST(SweepSlurm, JobScriptRunsTheGivenIndicesWithTheirCommands) {
  const auto runs = crossProduct({"smoke"}, {"none", "medium"}, {1}, {"baseline", "glosa"});
  SlurmOptions o;
  o.out_dir = "/out";
  o.runner_exe = "/bin/ecodrive";
  o.extra_args = {"--ego-route", "E1 E2"};
  o.slurm_args = {"--partition=short", "--time=00:10:00"};
  const std::string s = jobScript(runs, {1, 2, 3}, o);
  EXPECT_NE(s.find("#SBATCH --array=1-3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --partition=short\n#SBATCH --time=00:10:00\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/out/slurm/%A_%a.out\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("  0) run"), std::string::npos) << "a complete run is not in the job";
  EXPECT_NE(s.find("  2) run /out/smoke/medium/seed1/baseline /bin/ecodrive run --corridor smoke --controller "
                   "baseline --density medium --seed 1 --out /out/smoke/medium/seed1 --ego-route 'E1 E2' ;;\n"),
            std::string::npos)
      << s;
  // #SBATCH lines are read only before the first command.
  EXPECT_LT(s.rfind("#SBATCH"), s.find("set -u"));
}

TEST(SweepSlurm, SlurmArgMustBeOneOption) {
  EXPECT_NO_THROW(checkSlurmArg("--mem=4G"));
  EXPECT_NE(errorOf([] { checkSlurmArg("short"); }).find("--slurm-arg 'short': expected one sbatch option"),
            std::string::npos);
  EXPECT_NE(errorOf([] { checkSlurmArg("--x\n#SBATCH --y"); }).find("--slurm-arg"), std::string::npos);
}

TEST(SweepManifest, SweptKeysMayDifferNothingElse) {
  const json a = manifest("paper", "n1", 1), b = manifest("paper", "n1", 2);
  EXPECT_EQ(configCore(a), configCore(b));  // seed and out are swept
  EXPECT_NO_THROW(checkOneConfiguration({{"a/run.json", "smoke", "none", a}, {"b/run.json", "smoke", "none", b}}));
  const std::string other_grid = errorOf([&] {
    checkOneConfiguration({{"a/run.json", "smoke", "none", a}, {"c/run.json", "smoke", "none", manifest("coarse", "n1", 3)}});
  });
  EXPECT_NE(other_grid.find("a/run.json and c/run.json differ in /options/grid (\"paper\" vs \"coarse\")"),
            std::string::npos)
      << other_grid;
  // Another net for the same corridor and density is another configuration; for another density it may be.
  const json c = manifest("paper", "n2", 3);
  EXPECT_NO_THROW(checkOneConfiguration({{"a", "smoke", "none", a}, {"c", "smoke", "medium", c}}));
  const std::string other_net =
      errorOf([&] { checkOneConfiguration({{"a", "smoke", "none", a}, {"c", "smoke", "none", c}}); });
  EXPECT_NE(other_net.find("differ in their input files: /inputs/net/0/sha256 (\"n1\" vs \"n2\")"), std::string::npos)
      << other_net;
  json d = a;
  d["ecodrive_version"] = "v2";
  EXPECT_NE(errorOf([&] { checkOneConfiguration({{"a", "smoke", "none", a}, {"d", "smoke", "heavy", d}}); })
                .find("/ecodrive_version (\"v1\" vs \"v2\")"),
            std::string::npos);
  // The same files from another checkout (other paths, same hashes) are the same inputs.
  json e = a;
  e["inputs"]["net"][0]["path"] = "/elsewhere/smoke.net.xml";
  EXPECT_NO_THROW(checkOneConfiguration({{"a", "smoke", "none", a}, {"e", "smoke", "none", e}}));
}

TEST(SweepCollect, FindsTheRunsInPlanOrderThenTheRest) {
  const fs::path dir = fs::temp_directory_path() / ("eco_sweep_engines_" + std::to_string(getpid()));
  fs::remove_all(dir);
  for (const char* run : {"smoke/medium/seed1/glosa", "smoke/none/seed1/baseline", "smoke/none/seed2/glosa",
                          "smoke/heavy/seed1/baseline", "smoke/none/seedx/baseline", "smoke/none/seed3/empty"}) {
    fs::create_directories(dir / run);
    if (std::string(run).find("empty") == std::string::npos) std::ofstream(dir / run / "run.log") << "# x\n";
  }
  const auto plan = crossProduct({"smoke"}, {"medium", "none"}, {1}, {"glosa", "baseline"});
  std::vector<std::string> got;
  for (const auto& k : runsInFolder(dir, plan)) got.push_back(describe(k));
  fs::remove_all(dir);
  EXPECT_EQ(got, (std::vector<std::string>{"smoke/medium/seed1/glosa", "smoke/none/seed1/baseline",
                                           "smoke/none/seed2/glosa", "smoke/heavy/seed1/baseline"}));
}
