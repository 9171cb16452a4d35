// The oracle's actuated-signal timings from a first run's signals.csv (cosim/runner/oracle_timings.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "../error_of.hpp"
#include "cosim/runner/oracle_timings.hpp"
#include "signal_fixtures.hpp"

namespace eco::cosim {
namespace {

using fixture::oneSignalRoad;

std::string writeLog(const std::string& name, const std::string& text) {
  const std::string path = std::string(ECO_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Greens merged per signal; the green cut by the log's end completed to the last one's length, then the last cycle
// (60 s: green starts 10 and 70) repeated.
TEST(OracleTimings, LoggedGreensThenTheLastCycleRepeated) {
  const std::string path = writeLog("oracle_timings_ok.csv",
                                    "signal_id,position_m,t_start_s,t_end_s,state\n"
                                    "tl,500.00,10.00,25.00,G\ntl,500.00,25.00,40.00,g\ntl,500.00,40.00,43.00,y\n"
                                    "tl,500.00,43.00,70.00,r\ntl,500.00,70.00,100.00,G\ntl,500.00,100.00,130.00,r\n"
                                    "tl,500.00,130.00,135.00,G\n");
  const std::vector<dp::CorridorSignal> s = readLoggedTimings(path, oneSignalRoad(), 260.0);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_EQ(s[0].green.size(), 5u);
  const double want[5][2] = {{10, 40}, {70, 100}, {130, 160}, {190, 220}, {250, 280}};
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(s[0].green[i].start_s, want[i][0]) << i;
    EXPECT_DOUBLE_EQ(s[0].green[i].end_s, want[i][1]) << i;
  }
  EXPECT_DOUBLE_EQ(s[0].known_until_s, 260.0);
}

TEST(OracleTimings, BadLogsAreNamedWithTheLine) {
  const RouteGeometry g = oneSignalRoad();
  const std::string header = writeLog("oracle_timings_header.csv", "id,pos\n");
  EXPECT_NE(test::errorOf([&] { readLoggedTimings(header, g, 100.0); }).find("line 1: expected the header"),
            std::string::npos);
  const std::string other = writeLog("oracle_timings_other.csv",
                                     "signal_id,position_m,t_start_s,t_end_s,state\ntl,500.00,0.00,5.00,G\n"
                                     "xx,900.00,0.00,5.00,G\n");
  EXPECT_NE(test::errorOf([&] { readLoggedTimings(other, g, 100.0); }).find("line 3: signal xx at 900.00 m is not on"),
            std::string::npos);
  const std::string bad = writeLog("oracle_timings_number.csv",
                                   "signal_id,position_m,t_start_s,t_end_s,state\ntl,500.00,zero,5.00,G\n");
  EXPECT_NE(test::errorOf([&] { readLoggedTimings(bad, g, 100.0); }).find("line 2: 'zero' is not a number"),
            std::string::npos);
  EXPECT_NE(test::errorOf([&] { readLoggedTimings("/nonexistent/signals.csv", g, 100.0); }).find("cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace eco::cosim
