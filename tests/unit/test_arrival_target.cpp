// The arrival target (dp/arrival_target.hpp): the corridor DP's minimum-time trip plus a slack, on roads
// whose fastest trip is known by hand.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "dp/arrival_target.hpp"
#include "dp_test_fixtures.hpp"

namespace eco::dp {
namespace {

constexpr float kLength_m = 1000.0f;
constexpr float kLimit_mps = 15.0f;

// A flat road at one limit, with a signal half way when with_signal.
route::Route flatRoad(bool with_signal) {
  route::RouteSpec spec;
  spec.name = with_signal ? "flat-signal" : "flat";
  spec.length_m = kLength_m;
  spec.speed = {{0.0f, kLimit_mps, 0.0f}};
  if (with_signal) spec.signals = {{1, kLength_m / 2.0f}};
  return route::buildRoute(spec);
}

double fastestFromLimit(const route::Route& r, const std::vector<CorridorSignal>& signals, double t0_s) {
  return minimumTimeArrival_s(r, coarseGrid(), vehicle(), DpSettings{}, CorridorOptions{}, 0, kLimit_mps, t0_s,
                              signals);
}

// Entered at the limit, the fastest trip holds it: length / limit, less only what the torque grid loses
// holding the limit from below.
TEST(ArrivalTarget, AnOpenRoadAtItsLimitTakesLengthOverLimit) {
  const double t0_s = 20.0;
  const double by_hand_s = kLength_m / kLimit_mps;
  const double t_min_s = fastestFromLimit(flatRoad(false), {}, t0_s) - t0_s;
  EXPECT_GE(t_min_s, by_hand_s - 1e-3);
  EXPECT_LE(t_min_s, by_hand_s * 1.01);
}

// A signal half way, red from 1 s until 30 s after the car would reach it at the limit: no car crosses before
// that green, and after it the second half at the limit takes half the length over the limit. A driver who
// slows in time crosses at the limit as the green starts, so the fastest trip is that sum (to the time
// axis' resolution).
TEST(ArrivalTarget, ARedHalfWayDelaysTheFastestTripToItsGreen) {
  const double green_s = kLength_m / 2.0 / kLimit_mps + 30.0;
  const std::vector<CorridorSignal> signals = {{1, {{0.0, 1.0}, {green_s, 1.0e6}}, 1.0e6}};
  const double by_hand_s = green_s + kLength_m / 2.0 / kLimit_mps;
  const double t_min_s = fastestFromLimit(flatRoad(true), signals, 0.0);
  EXPECT_GE(t_min_s, by_hand_s - 1e-3);
  EXPECT_LE(t_min_s, by_hand_s + coarseGrid().dt_grid_s);
}

TEST(ArrivalTarget, TheSlackIsAShareOfTheRemainingMinimumTrip) {
  EXPECT_DOUBLE_EQ(arrivalTarget_s(10.0, 110.0, 0.05), 115.0);
  EXPECT_DOUBLE_EQ(arrivalTarget_s(10.0, 110.0, 0.0), 110.0);
  EXPECT_THROW(arrivalTarget_s(10.0, 110.0, -0.1), std::invalid_argument);
  EXPECT_THROW(arrivalTarget_s(10.0, 5.0, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace eco::dp
