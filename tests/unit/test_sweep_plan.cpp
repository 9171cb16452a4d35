// `ecodrive sweep`, the pure part: lists, the cross product and its folders, the child command line, the
// strict summary.json reader and resume detection (tools/ecodrive/sweep.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "sweep.hpp"
#include "../error_of.hpp"

namespace fs = std::filesystem;
using namespace eco::sweep;

namespace {

// The shape cosim/runner/scenario.cpp's summaryJson writes (abridged, same value kinds).
const char* kSummary = R"({
  "controller": "dp-mpc",
  "complete": true,
  "error": "",
  "corridor": "urban",
  "seed": 7,
  "fuel_g": 412.5,
  "fuel_corrected_g": 410.123456789,
  "travel_time_s": 640.2,
  "stops": 2,
  "soc_end": null,
  "override_causes": {"leader": 12, "signal": 3},
  "empty_causes": {},
  "solver_ms_var": 1.25e-3,
  "note": "a \"quoted\" \\ path\n\u0041"
}
)";

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("eco_sweep_test_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

using eco::test::errorOf;

}  // namespace

TEST(SweepLists, SplitsTrimsAndRefusesEmptyOrRepeatedItems) {
  EXPECT_EQ(splitList("none, light ,medium", "--densities"), (std::vector<std::string>{"none", "light", "medium"}));
  EXPECT_EQ(splitList("baseline", "--controllers"), (std::vector<std::string>{"baseline"}));
  EXPECT_NE(errorOf([] { splitList("", "--densities"); }).find("--densities"), std::string::npos);
  EXPECT_NE(errorOf([] { splitList("a,,b", "--densities"); }).find("empty item"), std::string::npos);
  EXPECT_NE(errorOf([] { splitList("a,b,", "--densities"); }).find("trailing"), std::string::npos);
  EXPECT_NE(errorOf([] { splitList("a,b,a", "--controllers"); }).find("'a' given twice"), std::string::npos);
}

TEST(SweepLists, SeedsTakeItemsAndRanges) {
  EXPECT_EQ(parseSeeds("1,2,3"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(parseSeeds("1-3,7"), (std::vector<int>{1, 2, 3, 7}));
  EXPECT_EQ(parseSeeds("0"), (std::vector<int>{0}));
  EXPECT_NE(errorOf([] { parseSeeds("1,x"); }).find("'x': expected an integer"), std::string::npos);
  EXPECT_NE(errorOf([] { parseSeeds("3-1"); }).find("expected A <= B"), std::string::npos);
  EXPECT_NE(errorOf([] { parseSeeds("-1"); }).find("'-1'"), std::string::npos);
  EXPECT_NE(errorOf([] { parseSeeds("1,1-2"); }).find("seed 1 given twice"), std::string::npos);
  EXPECT_NE(errorOf([] { parseSeeds("2.5"); }).find("'2.5'"), std::string::npos);
}

TEST(SweepPlan, CrossProductOrderAndCount) {
  const auto runs =
      crossProduct({"urban"}, {"none", "light", "medium", "heavy"}, {1, 2, 3}, {"baseline", "glosa", "dp-mpc"});
  ASSERT_EQ(runs.size(), 36u);
  EXPECT_EQ(describe(runs[0]), "urban/none/seed1/baseline");
  EXPECT_EQ(describe(runs[2]), "urban/none/seed1/dp-mpc");
  EXPECT_EQ(describe(runs[3]), "urban/none/seed2/baseline");
  EXPECT_EQ(describe(runs[35]), "urban/heavy/seed3/dp-mpc");
  // Every combination exactly once.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (std::size_t j = i + 1; j < runs.size(); ++j) EXPECT_NE(describe(runs[i]), describe(runs[j]));
  }
}

TEST(SweepPlan, CorridorPathsGetTheirStemAsFolder) {
  EXPECT_EQ(corridorLabel("urban"), "urban");
  EXPECT_EQ(corridorLabel("/data/nets/my_city.sumocfg"), "my_city");
  const auto runs = crossProduct({"smoke", "/x/city.sumocfg"}, {"none"}, {1}, {"baseline"});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].corridor, "/x/city.sumocfg");
  EXPECT_EQ(runs[1].label, "city");
  EXPECT_NE(errorOf([] {
              crossProduct({"/a/urban.sumocfg", "urban"}, {"none"}, {1}, {"baseline"});
            }).find("share the folder 'urban'"),
            std::string::npos);
}

TEST(SweepPlan, FoldersAndChildCommandLine) {
  const RunKey k{"/x/city.sumocfg", "city", "medium", 4, "dp-mpc"};
  EXPECT_EQ(runFolder("/out", k), fs::path("/out/city/medium/seed4"));
  EXPECT_EQ(summaryPath("/out", k), fs::path("/out/city/medium/seed4/dp-mpc/summary.json"));
  EXPECT_EQ(logPath("/out", k), fs::path("/out/city/medium/seed4/dp-mpc/run.log"));
  const std::vector<std::string> argv = childArgv("/out", k, {"--grid", "coarse", "--strict"});
  const std::vector<std::string> expected = {
      "ecodrive", "run", "--corridor", "/x/city.sumocfg",        "--controller", "dp-mpc", "--density", "medium",
      "--seed",   "4",   "--out",      "/out/city/medium/seed4", "--grid",       "coarse", "--strict"};
  EXPECT_EQ(argv, expected);
}

TEST(SweepJson, ReadsTheRunsSummaryShape) {
  const FlatJson j = FlatJson::parse(kSummary, "summary.json");
  EXPECT_EQ(j.string("controller"), "dp-mpc");
  EXPECT_TRUE(j.flag("complete"));
  EXPECT_EQ(j.string("error"), "");
  EXPECT_DOUBLE_EQ(j.number("seed"), 7.0);
  EXPECT_DOUBLE_EQ(j.number("fuel_corrected_g"), 410.123456789);
  EXPECT_EQ(j.find("fuel_corrected_g")->text, "410.123456789");  // kept as written for results.csv
  EXPECT_DOUBLE_EQ(j.number("solver_ms_var"), 1.25e-3);
  EXPECT_EQ(j.find("soc_end")->kind, JsonValue::Kind::kNull);
  EXPECT_DOUBLE_EQ(j.number("override_causes.leader"), 12.0);
  EXPECT_DOUBLE_EQ(j.number("override_causes.signal"), 3.0);
  EXPECT_EQ(j.find("empty_causes"), nullptr);
  EXPECT_EQ(j.string("note"), "a \"quoted\" \\ path\nA");
  ASSERT_GE(j.entries().size(), 3u);
  EXPECT_EQ(j.entries()[0].first, "controller");  // order kept
  EXPECT_EQ(j.entries()[2].first, "error");
}

TEST(SweepJson, TypedAccessNamesFileAndKey) {
  const FlatJson j = FlatJson::parse(kSummary, "/o/summary.json");
  EXPECT_EQ(errorOf([&] { j.number("collisions"); }),
            "/o/summary.json: key \"collisions\" is missing (expected a number)");
  EXPECT_EQ(errorOf([&] { j.number("controller"); }), "/o/summary.json: key \"controller\": expected a number");
  EXPECT_EQ(errorOf([&] { j.flag("stops"); }), "/o/summary.json: key \"stops\": expected true or false");
}

TEST(SweepJson, RefusesWhatARunDoesNotWrite) {
  auto err = [](const std::string& text) { return errorOf([&] { FlatJson::parse(text, "f.json"); }); };
  EXPECT_NE(err(R"({"a": [1, 2]})").find("f.json: expected key \"a\": a string, number, true, false or null (no arrays"),
            std::string::npos);
  EXPECT_NE(err("[1]").find("f.json: expected an object"), std::string::npos);
  EXPECT_NE(err(R"({"a": 1} x)").find("f.json: offset 10: parse error at line 1, column 10: syntax error"), std::string::npos);
  EXPECT_NE(err(R"({"a": 1, "a": 2})").find("\"a\" repeats"), std::string::npos);
  EXPECT_NE(err(R"({"a": {"b": 1}, "a.b": 2})").find("\"a.b\" repeats"), std::string::npos);
  EXPECT_NE(err(R"({"a": 01})").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": 1.})").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": nan})").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": {"b": {"c": 1}}})").find("nest one level only"), std::string::npos);
  EXPECT_NE(err(R"({"a": "x)").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": 1)").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": 1,})").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err("").find("f.json: offset"), std::string::npos);
  EXPECT_NE(err(R"({"a": "\q"})").find("f.json: offset"), std::string::npos);
  EXPECT_EQ(FlatJson::parse(R"({"a": "\u00e9"})", "f.json").string("a"), "\xc3\xa9");  // UTF-8
}

TEST(SweepResume, CompleteOnlyWhenTheSummarySaysSoForThisController) {
  TempDir tmp;
  const RunKey k{"smoke", "smoke", "none", 1, "glosa"};
  EXPECT_EQ(runState(tmp.path(), k), RunState::kMissing);
  writeFile(summaryPath(tmp.path(), k), R"({"controller": "glosa", "complete": false, "error": "SUMO died"})");
  EXPECT_EQ(runState(tmp.path(), k), RunState::kIncomplete);
  writeFile(summaryPath(tmp.path(), k), R"({"controller": "glosa", "complete": tr)");  // cut short
  EXPECT_EQ(runState(tmp.path(), k), RunState::kIncomplete);
  writeFile(summaryPath(tmp.path(), k), R"({"controller": "baseline", "complete": true})");  // not this run's
  EXPECT_EQ(runState(tmp.path(), k), RunState::kIncomplete);
  writeFile(summaryPath(tmp.path(), k), R"({"controller": "glosa", "complete": true})");
  EXPECT_EQ(runState(tmp.path(), k), RunState::kComplete);
  // What a killed run leaves (a trace and the run's temporary summary) is not complete.
  const RunKey killed{"smoke", "smoke", "none", 2, "glosa"};
  writeFile(controllerFolder(tmp.path(), killed) / "trace.csv", "time_s,distance_m\n0,0\n");
  writeFile(controllerFolder(tmp.path(), killed) / ".summary.json.partial",
            R"({"controller": "glosa", "complete": true})");
  EXPECT_EQ(runState(tmp.path(), killed), RunState::kMissing);
}

TEST(SweepFiles, AtomicWriteLeavesNoPartialFile) {
  TempDir tmp;
  const fs::path p = tmp.path() / "table.md";
  writeFileAtomically(p, "one\n");
  writeFileAtomically(p, "two\n");
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "two");
  EXPECT_FALSE(fs::exists(tmp.path() / "table.md.partial"));
  EXPECT_NE(errorOf([&] { writeFileAtomically(tmp.path() / "no" / "such" / "dir.csv", "x"); }).find("cannot write"),
            std::string::npos);
}
