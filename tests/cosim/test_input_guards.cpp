// Guards against hostile input and faults: NaN at a table lookup, a corrupt route-DP cache, a cut-short MPC
// record, input paths that are not regular files, and work estimates over their limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "mpc/mpc_record.hpp"
#include "dp/problem_builder.hpp"
#include "dp/route_dp.hpp"
#include "dp/work_limits.hpp"
#include "model/tables.hpp"
#include "params/input_file.hpp"
#include "params/vehicle_config.hpp"
#include "../error_of.hpp"

namespace fs = std::filesystem;

namespace {

std::string tempDir(const std::string& name) {
  const fs::path d = fs::path(ECO_BINARY_DIR) / "test-guards" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

using eco::test::errorOf;

}  // namespace

TEST(Tables, NaNCoordinateTakesTheFirstCellInsteadOfIndexingMemory) {
  int i = -7;
  float frac = -1.0f;
  eco::model::locate(std::numeric_limits<float>::quiet_NaN(), 0.0f, 1.0f, 10, &i, &frac);
  EXPECT_EQ(i, 0);
  EXPECT_EQ(frac, 0.0f);
  eco::model::Table2D<4, 3> t;
  for (int k = 0; k < 12; ++k) t.z[k] = static_cast<float>(k + 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(eco::model::lookup(t, nan, nan), 1.0f);
  eco::model::locate(std::numeric_limits<float>::infinity(), 0.0f, 1.0f, 10, &i, &frac);
  EXPECT_EQ(i, 8);
  eco::model::locate(-std::numeric_limits<float>::infinity(), 0.0f, 1.0f, 10, &i, &frac);
  EXPECT_EQ(i, 0);
}

TEST(RouteDpCache, CorruptPayloadIsRecomputedNotUsed) {
  using namespace eco::dp;
  const eco::model::VehicleParams vp = eco::params::loadVehicle(eco::params::defaultVehicleIni());
  GridOptions opt;
  opt.sizes = kCoarseSizes;
  const GridSpec g = makeGrid(opt, vp);
  const BenchScenario sc = makeBenchScenario(g, vp);
  const DpSettings st;
  const std::string dir = tempDir("route-dp");
  const RouteValue fresh = loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, dir);
  ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  const fs::path file = fs::directory_iterator(dir)->path();
  {
    // Header intact, garbage in the middle of the table.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
    const char junk[16] = {'g', 'a', 'r', 'b', 'a', 'g', 'e', '!', 1, 2, 3, 4, 5, 6, 7, 8};
    f.write(junk, sizeof junk);
  }
  testing::internal::CaptureStderr();
  const RouteValue again = loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, dir);
  const std::string said = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(again.value == fresh.value) << "the corrupt table must not be used";
  EXPECT_NE(said.find("checksum does not match): recomputing"), std::string::npos) << said;
  fs::resize_file(file, fs::file_size(file) - 3);  // cut short
  testing::internal::CaptureStderr();
  EXPECT_TRUE(loadOrSolveRouteDp(sc.route, g, vp, st, sc.soc_start, dir).value == fresh.value);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("recomputing"), std::string::npos);
}

namespace {

// A record of n solves, optionally without its end line.
std::string writeRecord(const std::string& path, int n, bool end) {
  std::ostringstream o;
  eco::mpcrec::Header h;
  h.route.name = "r";
  h.route.length_m = 100.0f;
  h.route.dd_m = 10.0f;
  eco::mpcrec::writeHeader(o, h);
  for (int k = 0; k < n; ++k) {
    eco::mpcrec::Solve s;
    s.in.station = k;
    s.in.t_s = k;
    eco::mpcrec::writeSolve(o, s);
  }
  if (end) eco::mpcrec::writeEnd(o, n);
  std::ofstream(path) << o.str();
  return o.str();
}

}  // namespace

TEST(MpcRecord, CutShortRecordIsAnError) {
  const std::string dir = tempDir("record");
  const std::string path = dir + "/r.mpc";
  eco::mpcrec::Header h;
  std::vector<eco::mpcrec::Solve> solves;
  writeRecord(path, 5, true);
  eco::mpcrec::read(path, &h, &solves);
  EXPECT_EQ(solves.size(), 5u);
  writeRecord(path, 5, false);  // a record cut at a line boundary
  solves.clear();
  EXPECT_NE(errorOf([&] { eco::mpcrec::read(path, &h, &solves); }).find("no end line after 5 solves"),
            std::string::npos);
  // An end line whose count disagrees: lines lost in the middle.
  const std::string text = writeRecord(path, 5, true);
  std::string cut = text;
  const size_t at = cut.find("solve 2 ");
  cut.erase(at, cut.find('\n', at) - at + 1);
  std::ofstream(path) << cut;
  solves.clear();
  EXPECT_NE(errorOf([&] { eco::mpcrec::read(path, &h, &solves); }).find("end line says 5 solves, the record holds 4"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { eco::mpcrec::read(dir, &h, &solves); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(errorOf([&] { eco::mpcrec::read("/dev/zero", &h, &solves); }).find("not a regular file"),
            std::string::npos);
}

// A record's route line is bounded before mpc-replay builds the route: a length of 2.4e14 m (a fuzzer's
// input) used to allocate the stations without limit.
TEST(MpcRecord, RouteOverTheStationLimitIsAnError) {
  const std::string path = tempDir("record_route") + "/r.mpc";
  const std::string text = writeRecord(path, 2, true);
  eco::mpcrec::Header h;
  std::vector<eco::mpcrec::Solve> solves;
  for (const char* route : {"route r 240000000000001 26", "route r 100 0.01", "route r 5 10", "route r 1e30 10"}) {
    std::string bad = text;
    const size_t at = bad.find("route r ");
    bad.replace(at, bad.find('\n', at) - at, route);
    std::ofstream(path) << bad;
    solves.clear();
    EXPECT_NE(errorOf([&] { eco::mpcrec::read(path, &h, &solves); }).find(":3: route line: length "),
              std::string::npos)
        << route;
  }
  EXPECT_NE(errorOf([] {
              eco::route::RouteSpec spec;
              spec.length_m = 2.4e14f;
              spec.dd_m = 26.0f;
              spec.speed.push_back({0.0f, 10.0f, 0.0f});
              eco::route::buildRoute(spec);
            }).find("below 1e9 stations"),
            std::string::npos);
}

TEST(InputFile, DirectoriesDevicesAndHugeFilesAreRefusedByName) {
  const std::string dir = tempDir("input");
  EXPECT_NE(errorOf([&] { eco::params::requireInputFile(dir, "a CSV table"); }).find(dir + ": is a directory"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { eco::params::requireInputFile("/dev/zero", "a CSV table"); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { eco::params::requireInputFile(dir + "/none", "x"); }).find("no such file"), std::string::npos);
  const std::string big = dir + "/big.csv";
  std::ofstream(big) << std::string(2048, 'x');
  EXPECT_NE(errorOf([&] { eco::params::requireInputFile(big, "a CSV table", 1024); }).find("2048 bytes, over the limit"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { eco::params::loadConfig(dir); }).find("is a directory, expected a vehicle parameter file"),
            std::string::npos);
}

TEST(WorkLimits, EstimatesOverTheLimitNameTheOptionAndTheEstimate) {
  EXPECT_EQ(errorOf([] { eco::dp::checkHorizonWork("paper", 20); }), "");
  EXPECT_NE(errorOf([] { eco::dp::checkHorizonWork("500,500,500,50,50", 20); })
                .find("--grid 500,500,500,50,50: 1.25e+08 states per horizon layer"),
            std::string::npos);
  EXPECT_NE(errorOf([] { eco::dp::checkHorizonWork("100,100,200,40,40", 20); })
                .find("transition evaluations per horizon solve, over the limit"),
            std::string::npos);
  EXPECT_NE(errorOf([] { eco::dp::checkHorizonWork("1,26,40,23,30", 20); }).find("every size >= 2"),
            std::string::npos);
  EXPECT_NE(errorOf([] { eco::dp::checkHorizonWork("99999999999,2,2,2,2", 20); }).find("NV,NSOC,NT,NTE,NTB (integers)"),
            std::string::npos)
      << "a size beyond int is refused, not wrapped";
  EXPECT_EQ(errorOf([] { eco::dp::checkRouteWork(4000.0, 10.0, "paper"); }), "");
  EXPECT_NE(errorOf([] { eco::dp::checkRouteWork(4000.0, 1e-9, "paper"); }).find("--dd 1e-09 m: the route of 4e+03 m"),
            std::string::npos);
  EXPECT_NE(errorOf([] { eco::dp::checkRouteWork(1.5e6, 10.0, "200,200,40,23,30"); })
                .find("the route DP table takes"),
            std::string::npos);
}
