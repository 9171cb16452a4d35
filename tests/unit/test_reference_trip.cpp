// The reference trip (dp/reference_trip.hpp): an ordinary driver's schedule through the signals, on roads whose
// times are known by hand; and the corridor DP's price against it (no second before its arrival counts).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "dp/corridor_dp.hpp"
#include "dp/reference_trip.hpp"
#include "dp_test_fixtures.hpp"

namespace eco::dp {
namespace {

constexpr float kLength_m = 1000.0f;
constexpr float kLimit_mps = 15.0f;
constexpr float kFeature_m = 500.0f;

enum class HalfWay { kNothing, kSignal, kStopSign };

// A flat road at one limit, with a signal or a stop sign half way.
route::Route flatRoad(HalfWay what) {
  route::RouteSpec spec;
  spec.name = "flat";
  spec.length_m = kLength_m;
  spec.speed = {{0.0f, kLimit_mps, 0.0f}};
  if (what == HalfWay::kSignal) spec.signals = {{1, kFeature_m}};
  if (what == HalfWay::kStopSign) spec.stop_signs_m = {kFeature_m};
  return route::buildRoute(spec);
}

// Signal 1 green until green_end_s and again from 60 s on, known for ever.
std::vector<CorridorSignal> greenUntil(double green_end_s, double known_until_s = 1.0e6) {
  return {{1, {{0.0, green_end_s}, {60.0, 1.0e6}}, known_until_s}};
}

// At the limit from the start the free road's acceleration is nil: it holds the limit, length / limit.
TEST(ReferenceTrip, AtTheLimitAnOpenRoadTakesLengthOverLimit) {
  const ReferenceTrip r = referenceTrip(flatRoad(HalfWay::kNothing), {}, 0, kLimit_mps, 10.0, {});
  EXPECT_NEAR(r.arrival_s - 10.0, kLength_m / kLimit_mps, 0.11);
  EXPECT_TRUE(r.known);
}

// From rest it loses what the start costs: at least v / (2 a_max) (a constant a_max to the limit), at most that
// with IDM's slower approach to the limit and the jerk-limited first second.
TEST(ReferenceTrip, FromRestTheStartCostsSeconds) {
  const ReferenceDriver d;
  const double lost_s = referenceTrip(flatRoad(HalfWay::kNothing), {}, 0, 0.0f, 0.0, {}).arrival_s -
                        kLength_m / kLimit_mps;
  EXPECT_GE(lost_s, kLimit_mps / (2.0 * d.accel_max_mps2));
  EXPECT_LE(lost_s, 2.0 * kLimit_mps / d.accel_max_mps2 + 1.0);
}

// At the limit the car is 15 m/s x t from the line; stopping at 4.5 m/s^2 takes 25 m (1.67 s). A green that ends
// 3 s before it would arrive (45 m out) is stopped for until the next green at 60 s; one that ends 1 s before
// (15 m out) is crossed in its yellow, as the baseline's driver does.
TEST(ReferenceTrip, ItStopsForAYellowItCanStopForAndCrossesOneItCannot) {
  const route::Route r = flatRoad(HalfWay::kSignal);
  const double at_line_s = kFeature_m / kLimit_mps;
  const double stopped_s = referenceTrip(r, {}, 0, kLimit_mps, 0.0, greenUntil(at_line_s - 3.0)).arrival_s;
  EXPECT_GE(stopped_s, 60.0 + (kLength_m - kFeature_m) / kLimit_mps);
  EXPECT_LE(stopped_s, 60.0 + (kLength_m - kFeature_m) / kLimit_mps + 2.0 * kLimit_mps / 2.6 + 2.0);
  const double crossed_s = referenceTrip(r, {}, 0, kLimit_mps, 0.0, greenUntil(at_line_s - 1.0)).arrival_s;
  EXPECT_NEAR(crossed_s, kLength_m / kLimit_mps, 0.11);
}

// A stop sign costs the stand and the start from rest beyond the braking, at least the wait.
TEST(ReferenceTrip, AStopSignCostsItsWaitAndAStartFromRest) {
  const double open_s = referenceTrip(flatRoad(HalfWay::kNothing), {}, 0, kLimit_mps, 0.0, {}).arrival_s;
  const double stop_s = referenceTrip(flatRoad(HalfWay::kStopSign), {}, 0, kLimit_mps, 0.0, {}).arrival_s;
  EXPECT_GE(stop_s - open_s, ReferenceDriver{}.stop_sign_wait_s + kLimit_mps / (2.0 * 2.6));
  EXPECT_LE(stop_s - open_s, ReferenceDriver{}.stop_sign_wait_s + 12.0);
}

// A signal whose windows end before the car meets it counts as open there, so the trip may be early by a wait
// it did not know of: it says so.
TEST(ReferenceTrip, ASignalMetBeyondItsKnownWindowsMakesTheTripUnknown) {
  const route::Route r = flatRoad(HalfWay::kSignal);
  EXPECT_TRUE(referenceTrip(r, {}, 0, kLimit_mps, 0.0, greenUntil(1.0e5)).known);
  EXPECT_FALSE(referenceTrip(r, {}, 0, kLimit_mps, 0.0, greenUntil(1.0e5, 10.0)).known);
  EXPECT_FALSE(referenceTrip(r, {}, 0, kLimit_mps, 0.0, {}).known) << "a signal without windows";
}

// The real line: the same yellow, judged 4 m further on (the station of the signal is 500 m, its line 504 m),
// is crossed where the car is too near for a stop only from the real line's distance.
TEST(ReferenceTrip, ItJudgesTheYellowAtTheRealLine) {
  const route::Route r = flatRoad(HalfWay::kSignal);
  std::vector<double> line_m(r.stations(), -1.0);
  line_m[r.stationOf(kFeature_m)] = kFeature_m + 4.0;
  // 1.5 s before the station's line at 15 m/s: 22.5 m from it (cannot stop), 26.5 m from the real one (can).
  const std::vector<CorridorSignal> sig = greenUntil(kFeature_m / kLimit_mps - 1.5);
  const double after_green_s = 60.0 + (kLength_m - kFeature_m) / kLimit_mps;
  EXPECT_LT(referenceTrip(r, {}, 0, kLimit_mps, 0.0, sig).arrival_s, after_green_s);
  EXPECT_GT(referenceTrip(r, line_m, 0, kLimit_mps, 0.0, sig).arrival_s, after_green_s);
}

TEST(ReferenceTrip, RejectsAStationOutsideTheRouteAndAWrongLineVector) {
  const route::Route r = flatRoad(HalfWay::kNothing);
  EXPECT_THROW(referenceTrip(r, {}, -1, 0.0f, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(referenceTrip(r, {}, r.stations(), 0.0f, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(referenceTrip(r, std::vector<double>(3, -1.0), 0, 0.0f, 0.0, {}), std::invalid_argument);
  ReferenceDriver d;
  d.accel_max_mps2 = 0.0;
  EXPECT_THROW(referenceTrip(r, {}, 0, 0.0f, 0.0, {}, d), std::invalid_argument);
}

// The corridor DP's price against a reference arrival R with a deadline D after it (dp-mpc's default: D the
// reference's trip plus 5 %): J at the route's end is (1 - gamma) (R - t) before R, nothing up to D, the late
// cost after. A plan that would arrive before R spends the time on fuel and arrives by D. At gamma 0.5, where
// time is dear enough that the plan without R hurries (at 0.8 the bench corridor's greens leave it under 1 s);
// without D (and without the margin below) it took a later green, 36 s past R, which the free seconds before R
// made cheap.
TEST(ReferenceTrip, TheCorridorDpCountsNoSecondBeforeTheReference) {
  const GridSpec g = coarseGrid();
  const BenchScenario sc = makeBenchScenario(g, vehicle());
  DpSettings st;
  st.gamma = 0.5f;
  const std::vector<CorridorSignal> sigs =
      corridorSignals(forecastFixedTime(sc.route, sc.signals, 0, 0.0, 0.0f, 2000.0, st));
  CorridorOptions o;
  o.span_s = 400.0f;
  o.green_end_margin_s = 2.0f;  // the plan aims inside each green (CorridorDpOnBench.ArrivalDeadlineHurriesThePlan)
  CorridorDp c(sc.route, g, vehicle(), st, o);
  c.solve(0, 0.0, sigs);
  const double t_free_s = c.plan(0, 0.0f, 0.0).back().t_s;
  const double reference_s = t_free_s + 40.0;
  const double deadline_s = reference_s + 8.0;
  c.solve(0, 0.0, sigs, deadline_s, reference_s);
  const int last = sc.route.stations() - 1;
  EXPECT_NEAR(c.value(last, 10.0f, reference_s - 10.0), (1.0f - st.gamma) * 10.0f, 1e-3f);
  EXPECT_EQ(c.value(last, 10.0f, reference_s + 4.0), 0.0f);
  EXPECT_NEAR(c.value(last, 10.0f, deadline_s + 10.0), o.late_cost_per_s * 10.0f, 1e-3f);
  const auto unhurried = c.plan(0, 0.0f, 0.0);
  ASSERT_EQ(static_cast<int>(unhurried.size()), sc.route.stations());
  EXPECT_GT(unhurried.back().t_s, t_free_s + 2.0) << "the free seconds must be spent";
  EXPECT_LE(unhurried.back().t_s, deadline_s + 2.0 * g.dt_grid_s) << "past the deadline a second is late";
  std::printf("corridor plan: %.1f s without, %.1f s with a reference at %.1f s and a deadline at %.1f s\n",
              t_free_s, unhurried.back().t_s, reference_s, deadline_s);
}

}  // namespace
}  // namespace eco::dp
