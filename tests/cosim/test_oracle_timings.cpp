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

// Each green a yellow follows ends the entry time into it, never past the yellow; one with a red after it keeps
// its end. The logged cycle repeats with the longer greens.
TEST(OracleTimings, AGreenEndsItsPermissiveYellowLaterWithinTheYellow) {
  dp::CorridorSignal s{0, {{10, 40}, {70, 100}, {130, 150}}, 200};
  addYellowEntry(&s, {{40, 43}, {100, 101}, {160, 163}}, 2.0);
  EXPECT_DOUBLE_EQ(s.green[0].end_s, 42.0);
  EXPECT_DOUBLE_EQ(s.green[1].end_s, 101.0);  // a 1 s yellow: entered within it only
  EXPECT_DOUBLE_EQ(s.green[2].end_s, 150.0);  // red after it
  addYellowEntry(&s, {{40, 43}}, 2.0);         // given again: no further
  EXPECT_DOUBLE_EQ(s.green[0].end_s, 42.0);

  const std::vector<PhaseEvent> phases = {{'G', 5.0, 40.0, 40.0, 40.0, 1.0},
                                          {'y', kUnknownStart_s, 43.0, 43.0, 43.0, 1.0},
                                          {'r', kUnknownStart_s, 70.0, 70.0, 70.0, 1.0},
                                          {'G', kUnknownStart_s, 100.0, 100.0, 100.0, 1.0},
                                          {'y', kUnknownStart_s, 103.0, 103.0, 103.0, 1.0}};
  const std::vector<route::GreenWindow> y = yellowIntervals(phases, 20.0);
  ASSERT_EQ(y.size(), 2u);
  EXPECT_DOUBLE_EQ(y[0].start_s, 40.0);
  EXPECT_DOUBLE_EQ(y[0].end_s, 43.0);
  EXPECT_DOUBLE_EQ(y[1].start_s, 100.0);

  const std::string path = writeLog("oracle_timings_yellow.csv",
                                    "signal_id,position_m,t_start_s,t_end_s,state\n"
                                    "tl,500.00,10.00,40.00,G\ntl,500.00,40.00,43.00,y\ntl,500.00,43.00,70.00,r\n"
                                    "tl,500.00,70.00,100.00,G\ntl,500.00,100.00,103.00,y\ntl,500.00,103.00,130.00,r\n");
  const std::vector<dp::CorridorSignal> logged = readLoggedTimings(path, oneSignalRoad(), 200.0, {2.5});
  ASSERT_GE(logged[0].green.size(), 3u);
  EXPECT_DOUBLE_EQ(logged[0].green[0].end_s, 42.5);
  EXPECT_DOUBLE_EQ(logged[0].green[1].end_s, 102.5);
  EXPECT_DOUBLE_EQ(logged[0].green[2].start_s, 130.0);
  EXPECT_DOUBLE_EQ(logged[0].green[2].end_s, 162.5);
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
