// The scenario runner on the smoke corridor (built by the `corridors` target): a complete baseline run
// with every output key, dp-mpc reproducible to the byte (timing keys aside), strict mode safe, and bad
// input failing clearly with complete: false written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "cosim/runner/scenario.hpp"

namespace eco::cosim {
namespace {

namespace fs = std::filesystem;

const fs::path kTmp = fs::path(ECO_BINARY_DIR) / "tests" / "cosim" / "runner_out";

ScenarioConfig smoke(const std::string& controller, const std::string& out) {
  ScenarioConfig c;
  c.corridor = "smoke";
  c.corridors_dir = std::string(ECO_BINARY_DIR) + "/sumo_networks";
  c.controller = controller;
  c.warmup_s = 0.0;
  c.out_dir = (kTmp / out).string();
  c.mpc.grid = "coarse";
  c.mpc.backend = "cpu-parallel";
  c.mpc.cache_dir = (kTmp / "cache").string();
  c.quiet = true;
  return c;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// summary.json without the wall-clock keys (solver and run times differ from run to run by nature).
std::string withoutTiming(const std::string& json) {
  static const std::regex timing(
      "  \"(solver_ms_mean|solver_ms_var|solver_ms_max|wall_s|real_time_factor)\": [^\n]*\n"
      "|  \"wall_split\": \\{[^}]*\\},\n");
  return std::regex_replace(json, timing, "");
}

// summary.json is JSON whatever a message holds: quotes, backslashes, control characters and bytes that
// are not UTF-8 (a file name) survive a parse; a non-finite number is null; the keys keep their order.
TEST(CosimRunner, SummaryJsonParsesWhateverTheMessageHolds) {
  RunSummary s;
  s.controller = "dp-mpc";
  s.error = "file \"a\\b.sumocfg\"\nline 2\x01 \xff";
  s.fuel_g = std::nan("");
  s.override_causes = {{"leader", 3}};
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(summaryJson(s));
  EXPECT_EQ(j.at("error").get<std::string>(), "file \"a\\b.sumocfg\"\nline 2\x01 \xEF\xBF\xBD");
  EXPECT_EQ(j.at("reason"), j.at("error"));
  EXPECT_TRUE(j.at("fuel_g").is_null());
  EXPECT_EQ(j.at("override_causes").at("leader"), 3);
  EXPECT_EQ(j.begin().key(), "controller");
  EXPECT_EQ((--j.end()).key(), "real_time_factor");
}

TEST(CosimRunner, BaselineOnSmokeCompletesWithEveryOutput) {
  const auto c = smoke("baseline", "baseline");
  const RunSummary s = runScenario(c);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(s.teleports, 0);
  EXPECT_EQ(s.red_light_violations, 0);
  EXPECT_GT(s.fuel_g, 10.0);
  EXPECT_NEAR(s.distance_m, 1500.0, 80.0);
  const std::string json = slurp(fs::path(c.out_dir) / "baseline" / "summary.json");
  for (const char* key : {"controller", "complete", "fuel_g", "fuel_corrected_g", "travel_time_s", "stops", "soc_start",
                          "soc_end", "red_light_violations", "collisions", "teleports", "overrides",
                          "infeasible_horizons", "solver_ms_mean", "solver_ms_var", "solver_ms_max"}) {
    EXPECT_NE(json.find(std::string("\"") + key + "\":"), std::string::npos) << key;
  }
  const std::string trace = slurp(fs::path(c.out_dir) / "baseline" / "trace.csv");
  EXPECT_EQ(trace.rfind("time_s,distance_m,speed_mps", 0), 0u);
  EXPECT_GT(std::count(trace.begin(), trace.end(), '\n'), 500);
  // What the plots draw the signals and stop signs from: smoke has three signals and a stop sign.
  const std::string signals = slurp(fs::path(c.out_dir) / "baseline" / "signals.csv");
  EXPECT_EQ(signals.rfind("signal_id,position_m,t_start_s,t_end_s,state\n", 0), 0u);
  EXPECT_NE(signals.find(",r\n"), std::string::npos);
  EXPECT_NE(signals.find(",G\n"), std::string::npos);
  const std::string stops = slurp(fs::path(c.out_dir) / "baseline" / "stop_signs.csv");
  EXPECT_EQ(stops.rfind("stop_id,position_m\nSTOP1,", 0), 0u);
}

TEST(CosimRunner, DpMpcRunsAreReproducible) {
  const RunSummary a = runScenario(smoke("dp-mpc", "rep_a"));
  const RunSummary b = runScenario(smoke("dp-mpc", "rep_b"));
  ASSERT_TRUE(a.complete);
  ASSERT_TRUE(b.complete);
  EXPECT_GT(a.solves, 10);
  // The wall time's split: parts within their wholes, the solves within the controller's steps.
  EXPECT_GT(a.wall_sumo_s, 0.0);
  EXPECT_GT(a.wall_corridor_dp_s, 0.0);
  EXPECT_GE(a.corridor_solves, 1);
  EXPECT_LE(a.wall_solves_s + a.wall_corridor_dp_s, a.wall_controller_s);
  EXPECT_LE(a.wall_sumo_s + a.wall_forecast_s + a.wall_controller_s, a.wall_drive_s);
  EXPECT_LT(a.wall_drive_s, a.wall_s);
  const std::string ja = withoutTiming(slurp(kTmp / "rep_a" / "dp-mpc" / "summary.json"));
  const std::string jb = withoutTiming(slurp(kTmp / "rep_b" / "dp-mpc" / "summary.json"));
  EXPECT_EQ(ja, jb);
}

// The runner driving a SUMO server that it launched (libtraci, ECO_SUMO_SERVER) gives the same summary as the
// default run: libsumo embedded in the full build (the two paths agree), a launched server in the client-only
// build (there the check is that the server path completes and repeats itself).
TEST(CosimRunner, LaunchedServerGivesTheDefaultSummary) {
  const RunSummary a = runScenario(smoke("dp-mpc", "default_sim"));
  auto c = smoke("dp-mpc", "launched_sim");
  c.sumo_binary = ECO_SUMO_SERVER;
  const RunSummary b = runScenario(c);
  ASSERT_TRUE(a.complete);
  ASSERT_TRUE(b.complete);
  EXPECT_GT(b.solves, 10);
  const std::string ja = withoutTiming(slurp(kTmp / "default_sim" / "dp-mpc" / "summary.json"));
  const std::string jb = withoutTiming(slurp(kTmp / "launched_sim" / "dp-mpc" / "summary.json"));
  EXPECT_EQ(ja, jb);
}

TEST(CosimRunner, StrictModeDpMpcIsSafeOnSmoke) {
  for (const char* density : {"none", "medium"}) {
    auto c = smoke("dp-mpc", std::string("strict_") + density);
    c.strict = true;
    c.density = density;
    c.warmup_s = std::string(density) == "none" ? 0.0 : 120.0;
    const RunSummary s = runScenario(c);
    EXPECT_TRUE(s.complete) << density;
    EXPECT_EQ(s.red_light_violations, 0) << density;
    EXPECT_EQ(s.collisions, 0) << density;
    EXPECT_EQ(s.teleports, 0) << density;
  }
}

void expectFailure(ScenarioConfig c, const std::string& needle) {
  try {
    runScenario(c);
    FAIL() << "no error for " << needle;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  const std::string json = slurp(fs::path(c.out_dir) / c.controller / "summary.json");
  EXPECT_NE(json.find("\"complete\": false"), std::string::npos) << json;
}

TEST(CosimRunner, BadInputFailsClearly) {
  auto c = smoke("baseline", "bad_corridor");
  c.corridor = "/nonexistent/corridor.sumocfg";
  expectFailure(c, "/nonexistent/corridor.sumocfg does not exist");

  c = smoke("baseline", "bad_edge");
  c.ego_route = {"eb01", "no_such_edge"};
  expectFailure(c, "edge 'no_such_edge' is not in the network");

  c = smoke("baseline", "bad_connection");
  c.ego_route = {"eb01", "eb03"};
  expectFailure(c, "is not connected to the next route edge 'eb03'");

  c = smoke("baseline", "bad_port");
  c.sumo_port = 9;  // discard: nobody speaks TraCI there
  expectFailure(c, "localhost:9");

  // A bad controller name is refused before it names a folder: nothing is written (it could be "../../x").
  c = smoke("warp-drive", "bad_controller");
  fs::remove_all(c.out_dir);
  EXPECT_THROW(
      try { runScenario(c); } catch (const ScenarioError& e) {
        EXPECT_NE(std::string(e.what()).find("expected baseline, glosa, eco-approach, dp-mpc or oracle"), std::string::npos) << e.what();
        throw;
      },
      ScenarioError);
  EXPECT_FALSE(fs::exists(fs::path(c.out_dir) / c.controller));
}

}  // namespace
}  // namespace eco::cosim
