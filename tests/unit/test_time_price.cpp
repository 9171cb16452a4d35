// The calibrated time price (dp/time_price.hpp, --gamma auto): the weight at which the open road's own trip takes its
// minimum time plus the slack, found to the bisection's resolution, on a road whose fastest trip is known by hand.
#include <gtest/gtest.h>

#include <cmath>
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
