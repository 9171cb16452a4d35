// The calibrated time price (dp/time_price.hpp, --gamma auto): the weight at which the open road's own trip takes its
// minimum time plus the slack, found to the bisection's resolution, on a road whose fastest trip is known by hand.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dp/time_price.hpp"
#include "dp_test_fixtures.hpp"

namespace eco::dp {
namespace {

constexpr float kLength_m = 600.0f;
constexpr float kLimit_mps = 15.0f;

route::Route flatRoad() {
  route::RouteSpec spec;
  spec.name = "flat";
  spec.length_m = kLength_m;
  spec.speed = {{0.0f, kLimit_mps, 0.0f}};
  return route::buildRoute(spec);
}

double openTrip_s(const route::Route& r, float gamma) {
  DpSettings st;
  st.gamma = gamma;
  return CorridorDp(r, coarseGrid(), vehicle(), st, CorridorOptions{}).openPlanTime_s(0, 0.0f);
}

// At gamma 0 every cost is a second, so V_open is the time itself: the time its policy adds up is V_open, and
// no less than the road at its limit (plus the start from rest).
TEST(TimePrice, AtGammaZeroThePolicysTimeIsTheValue) {
  const route::Route r = flatRoad();
  DpSettings st;
  st.gamma = 0.0f;
  const CorridorDp dp(r, coarseGrid(), vehicle(), st, CorridorOptions{});
  EXPECT_NEAR(dp.openPlanTime_s(0, 0.0f), dp.openValue(0, 0.0f), 1e-3 * dp.openValue(0, 0.0f));
  EXPECT_GT(dp.openPlanTime_s(0, 0.0f), kLength_m / kLimit_mps);
  EXPECT_TRUE(std::isnan(dp.openPlanTime_s(r.stations(), 0.0f)));
}

// The calibrated weight meets the target, and one bisection step above it does not: the largest such weight;
// more slack, more weight on fuel.
TEST(TimePrice, TheWeightIsTheLargestThatKeepsTheSlack) {
  const route::Route r = flatRoad();
  double last_gamma = 0.0;
  for (double slack : {0.01, 0.03}) {
    const TimePrice tp = calibrateTimePrice(r, coarseGrid(), vehicle(), DpSettings{}, CorridorOptions{}, slack);
    ASSERT_GT(tp.gamma, last_gamma) << slack;
    ASSERT_LT(tp.gamma, 1.0) << slack;
    EXPECT_DOUBLE_EQ(tp.t_min_s, openTrip_s(r, 0.0f));
    EXPECT_LE(tp.t_open_s, (1.0 + slack) * tp.t_min_s) << slack;
    EXPECT_GT(openTrip_s(r, static_cast<float>(tp.gamma + 1.0 / 2048.0)), (1.0 + slack) * tp.t_min_s) << slack;
    last_gamma = tp.gamma;
  }
}

// The cache gives back the calibrated price to the bit; a file of another key or cut short is calibrated again and
// replaced; another slack is another file.
TEST(TimePrice, TheCacheKeepsTheCalibratedPrice) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("eco_time_price_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const route::Route r = flatRoad();
  const TimePrice direct = calibrateTimePrice(r, coarseGrid(), vehicle(), DpSettings{}, CorridorOptions{}, 0.02);
  const auto cached = [&](double slack) {
    return loadOrCalibrateTimePrice(r, coarseGrid(), vehicle(), DpSettings{}, CorridorOptions{}, slack, dir.string());
  };
  const TimePrice first = cached(0.02);
  ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  const fs::path file = fs::directory_iterator(dir)->path();
  const TimePrice again = cached(0.02);
  for (const TimePrice& tp : {first, again}) {
    EXPECT_EQ(tp.gamma, direct.gamma);
    EXPECT_EQ(tp.t_min_s, direct.t_min_s);
    EXPECT_EQ(tp.t_open_s, direct.t_open_s);
  }
  std::ofstream(file) << "ecodrive time price 1\n0000000000000000 0x1p-1 1 1\n";  // another key
  EXPECT_EQ(cached(0.02).gamma, direct.gamma);
  std::ofstream(file) << "ecodrive time price 1\n";  // cut short
  EXPECT_EQ(cached(0.02).gamma, direct.gamma);
  std::string line;
  std::ifstream in(file);
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_NE(line.find(' '), std::string::npos) << "rewritten whole: " << line;
  EXPECT_NE(cached(0.04).gamma, direct.gamma);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
  fs::remove_all(dir);
}

TEST(TimePrice, ASlackOutOfRangeIsNamed) {
  try {
    calibrateTimePrice(flatRoad(), coarseGrid(), vehicle(), DpSettings{}, CorridorOptions{}, -0.1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slack"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eco::dp
