// SPaT forecast (cosim/spat_forecast.*): fixed-time windows are exact, actuated windows are certain, the
// paper's yellow rule, and the hand-over to the DP's SpatForecast.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "cosim/spat_forecast.hpp"
#include "dp/transition.hpp"
#include "signal_fixtures.hpp"

namespace eco::cosim {
namespace {

using fixture::actuatedProgram;
using fixture::fixedProgram;
using fixture::phase;

// The robust reading: green only where green is certain.
SpatOptions opts(double horizon = 80.0) {
  SpatOptions o;
  o.horizon_s = horizon;
  o.comfortable_decel_mps2 = 3.0;
  o.chance = false;
  return o;
}

SpatOptions chanceOpts(double horizon = 80.0) {
  SpatOptions o = opts(horizon);
  o.chance = true;
  return o;
}

// The history of `cycles` cycles in which the arterial green lasted green_s and the cross green cross_s.
SpatHistory learned(int cycles, double green_s, double cross_s) {
  SpatHistory h;
  const double durations[] = {green_s, 4.0, cross_s, 2.0};
  double t = 0.0;
  for (int c = 0; c < cycles; ++c) {
    for (int j = 0; j < 4; ++j) {
      h.observe(actuatedProgram(j, 0.0, 0.0), t);
      t += durations[j];
    }
  }
  h.observe(actuatedProgram(0, 0.0, 0.0), t);
  return h;
}

TEST(SpatForecast, FixedTimeWindowsAreTheProgramFromTheLivePhase) {
  // Green with 10 s left; far from the line, so the coming yellow is red.
  const auto w = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 10.0, opts());
  EXPECT_TRUE(w.exact);
  ASSERT_EQ(w.green.size(), 2u);
  EXPECT_DOUBLE_EQ(w.green[0].start_s, 100.0);
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 110.0);
  EXPECT_DOUBLE_EQ(w.green[1].start_s, 140.0);  // 110 + 4 yellow + 26 red
  EXPECT_DOUBLE_EQ(w.green[1].end_s, 170.0);
  // The next green would start at 200 > 180 = t_now + horizon.
  EXPECT_TRUE(isGreenAt(w, 105.0));
  EXPECT_FALSE(isGreenAt(w, 112.0));
  EXPECT_FALSE(isGreenAt(w, 139.9));
}

TEST(SpatForecast, WindowsAreClippedToTheHorizon) {
  const auto w = forecastSignal(fixedProgram(2, 5.0), 0, 0.0, 300.0, 10.0, opts(20.0));
  ASSERT_EQ(w.green.size(), 1u);
  EXPECT_DOUBLE_EQ(w.green[0].start_s, 5.0);
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 20.0);
}

TEST(SpatForecast, RunningYellowIsGreenOnlyWhenTheCarCannotStop) {
  // Yellow with 3 s left. At 15 m/s the critical braking distance is 15^2 / (2 * 3) = 37.5 m.
  const auto close = forecastSignal(fixedProgram(1, 3.0), 0, 50.0, 20.0, 15.0, opts());
  EXPECT_TRUE(close.yellow_as_green);
  ASSERT_FALSE(close.green.empty());
  EXPECT_DOUBLE_EQ(close.green[0].start_s, 50.0);
  EXPECT_DOUBLE_EQ(close.green[0].end_s, 53.0);

  const auto far = forecastSignal(fixedProgram(1, 3.0), 0, 50.0, 60.0, 15.0, opts());
  EXPECT_FALSE(far.yellow_as_green);
  ASSERT_FALSE(far.green.empty());
  EXPECT_DOUBLE_EQ(far.green[0].start_s, 79.0);  // 3 s yellow + 26 s red
}

TEST(SpatForecast, TheYellowAfterTheRunningGreenCountsWhenTheCarCannotStop) {
  const auto w = forecastSignal(fixedProgram(0, 2.0), 0, 0.0, 20.0, 15.0, opts());
  ASSERT_FALSE(w.green.empty());
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 6.0);  // 2 s green + 4 s yellow
  // The yellow of the next cycle is red: by then the car could plan a stop.
  ASSERT_EQ(w.green.size(), 2u);
  EXPECT_DOUBLE_EQ(w.green[1].start_s, 32.0);
  EXPECT_DOUBLE_EQ(w.green[1].end_s, 62.0);
}

TEST(SpatForecast, PermissiveYellowEntryExtendsEachGreenIntoItsYellow) {
  SpatOptions o = opts();
  o.yellow_entry_decel_mps2 = 4.0;
  // Green with 10 s left, far from the line at 16 m/s: each green ends 16 / (2 * 4) = 2 s into its 4 s
  // yellow.
  const auto w = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 16.0, o);
  ASSERT_EQ(w.green.size(), 2u);
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 112.0);
  EXPECT_DOUBLE_EQ(w.green[1].start_s, 140.0);
  EXPECT_DOUBLE_EQ(w.green[1].end_s, 172.0);
  // A running yellow 1 s old leaves 1 s of entry; one 3 s old leaves none.
  const auto young = forecastSignal(fixedProgram(1, 3.0), 0, 50.0, 80.0, 16.0, o);
  ASSERT_FALSE(young.green.empty());
  EXPECT_DOUBLE_EQ(young.green[0].start_s, 50.0);
  EXPECT_DOUBLE_EQ(young.green[0].end_s, 51.0);
  const auto old = forecastSignal(fixedProgram(1, 1.0), 0, 50.0, 80.0, 16.0, o);
  ASSERT_FALSE(old.green.empty());
  EXPECT_DOUBLE_EQ(old.green[0].start_s, 77.0);  // 1 s yellow + 26 s red
}

TEST(SpatForecast, UsesTheEgosLinkOfAMultiLinkProgram) {
  SignalProgram p = fixedProgram(0, 10.0);
  p.phases = {phase("rGG", 30), phase("ryy", 4), phase("rrr", 2), phase("Grr", 20), phase("yrr", 2), phase("rrr", 2)};
  const auto arterial = forecastSignal(p, 1, 0.0, 200.0, 10.0, opts());
  ASSERT_GE(arterial.green.size(), 1u);
  EXPECT_DOUBLE_EQ(arterial.green[0].end_s, 10.0);
  const auto cross = forecastSignal(p, 0, 0.0, 200.0, 10.0, opts());
  ASSERT_GE(cross.green.size(), 1u);
  EXPECT_DOUBLE_EQ(cross.green[0].start_s, 16.0);  // 10 + 4 + 2
  EXPECT_DOUBLE_EQ(cross.green[0].end_s, 36.0);
  EXPECT_THROW(forecastSignal(p, 3, 0.0, 200.0, 10.0, opts()), std::invalid_argument);
}

// An actuated program in its green (10-40 s), then yellow and red (10-30 s), elapsed_s into the green.
SignalProgram actuatedGreen(double to_switch_s, double elapsed_s) {
  SignalProgram p;
  p.tls_id = "A";
  p.type = SignalProgramType::kActuated;
  p.phases = {phase("G", 20, 10, 40), phase("y", 4), phase("r", 20, 10, 30)};
  p.current_phase = 0;
  p.time_to_next_switch_s = to_switch_s;
  p.elapsed_in_phase_s = elapsed_s;
  p.elapsed_known = true;
  return p;
}

TEST(SpatForecast, ActuatedIsGreenOnlyWhereGreenIsCertain) {
  const SignalProgram p = actuatedGreen(1.0, 5.0);
  const auto w = forecastSignal(p, 0, 0.0, 200.0, 10.0, opts(200.0));
  EXPECT_FALSE(w.exact);
  ASSERT_FALSE(w.green.empty());
  EXPECT_DOUBLE_EQ(w.green[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 5.0);  // min 10 - 5 elapsed
  // Next green starts in [5 + 4 + 10, 35 + 4 + 30] = [19, 69] and lasts >= 10: it may end at 29 < 69, so
  // no part of it is certain.
  EXPECT_EQ(w.green.size(), 1u);
}

TEST(SpatForecast, ACarPassingItsDetectorHoldsTheRunningActuatedGreen) {
  SignalProgram p = actuatedGreen(1.0, 12.0);  // past its minimum: the next switch is the gap-out
  auto greenEnd = [&](const SignalProgram& q) {
    return forecastSignal(q, 0, 0.0, 200.0, 10.0, opts(200.0)).green.at(0).end_s;
  };
  EXPECT_DOUBLE_EQ(greenEnd(p), 1.0) << "no detector known";
  p.detector_lead_s = {2.0};
  EXPECT_DOUBLE_EQ(greenEnd(p), 3.0) << "crossing by 1 + 2 s it passed its detector before the gap-out";
  p.max_gap_s = 1.5;
  EXPECT_DOUBLE_EQ(greenEnd(p), 2.5) << "its own gap holds the green no longer than max-gap";
  p.elapsed_in_phase_s = 38.5;
  p.max_gap_s = 3.0;
  EXPECT_DOUBLE_EQ(greenEnd(p), 1.5) << "nor beyond the phase's max duration";
  // With a permissive yellow entry (1 s at 9 m/s and 4.5 m/s^2) the later of the two, never their sum.
  p.elapsed_in_phase_s = 12.0;
  SpatOptions permissive = opts(200.0);
  permissive.yellow_entry_decel_mps2 = 4.5;
  auto entryEnd = [&](const SignalProgram& q) {
    return forecastSignal(q, 0, 0.0, 200.0, 9.0, permissive).green.at(0).end_s;
  };
  EXPECT_DOUBLE_EQ(entryEnd(p), 3.0);
  p.detector_lead_s = {0.5};
  EXPECT_DOUBLE_EQ(entryEnd(p), 2.0);
  p.detector_lead_s = {2.0};
  p.current_phase = 2;  // red: nothing to hold
  p.elapsed_in_phase_s = 12.0;
  SignalProgram no_detector = p;
  no_detector.detector_lead_s.clear();
  const auto red = forecastSignal(p, 0, 0.0, 200.0, 10.0, chanceOpts(200.0));
  const auto red_without = forecastSignal(no_detector, 0, 0.0, 200.0, 10.0, chanceOpts(200.0));
  ASSERT_EQ(red.green.size(), red_without.green.size());
  for (size_t i = 0; i < red.green.size(); ++i) {
    EXPECT_DOUBLE_EQ(red.green[i].start_s, red_without.green[i].start_s);
    EXPECT_DOUBLE_EQ(red.green[i].end_s, red_without.green[i].end_s);
  }
}

TEST(SpatForecast, ActuatedWithUnknownElapsedTrustsOnlyTheNextSwitch) {
  SignalProgram p;
  p.tls_id = "A";
  p.type = SignalProgramType::kActuated;
  p.phases = {phase("G", 20, 10, 40), phase("y", 4), phase("r", 20)};
  p.current_phase = 0;
  p.time_to_next_switch_s = 2.0;
  p.elapsed_known = false;
  const auto w = forecastSignal(p, 0, 0.0, 200.0, 10.0, opts());
  ASSERT_EQ(w.green.size(), 1u);
  EXPECT_DOUBLE_EQ(w.green[0].end_s, 2.0);
}

TEST(SpatForecast, ActuatedWithFixedDurationsEqualsFixedTime) {
  SignalProgram p = fixedProgram(0, 10.0);
  p.type = SignalProgramType::kActuated;
  p.elapsed_in_phase_s = 20.0;
  p.elapsed_known = true;
  const auto a = forecastSignal(p, 0, 100.0, 200.0, 10.0, opts());
  const auto f = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 10.0, opts());
  ASSERT_EQ(a.green.size(), f.green.size());
  for (size_t k = 0; k < a.green.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.green[k].start_s, f.green[k].start_s);
    EXPECT_DOUBLE_EQ(a.green[k].end_s, f.green[k].end_s);
  }
}

// Property: whatever durations an actuated controller picks within [min, max], the light is green at
// every time the forecast calls green.
TEST(SpatForecast, ActuatedWindowsHoldForEveryRealization) {
  std::mt19937 rng(7);
  SignalProgram p;
  p.tls_id = "A";
  p.type = SignalProgramType::kActuated;
  p.phases = {phase("Gr", 15, 8, 25), phase("yr", 3), phase("rr", 1),
              phase("rG", 12, 6, 20), phase("ry", 3), phase("rr", 1)};
  for (int trial = 0; trial < 300; ++trial) {
    p.current_phase = static_cast<int>(rng() % p.phases.size());
    const SignalPhase& cur = p.phases[p.current_phase];
    std::uniform_real_distribution<double> u(0.0, 1.0);
    p.elapsed_in_phase_s = u(rng) * cur.min_duration_s;
    p.elapsed_known = true;
    // The real remaining time: between the bounds the forecast assumes.
    const double rem_lo = std::max(0.0, cur.min_duration_s - p.elapsed_in_phase_s);
    const double rem_hi = cur.max_duration_s - p.elapsed_in_phase_s;
    p.time_to_next_switch_s = rem_lo * u(rng);
    const double rem = rem_lo + (rem_hi - rem_lo) * u(rng);
    for (int link = 0; link < 2; ++link) {
      const auto w = forecastSignal(p, link, 0.0, 500.0, 5.0, opts(120.0));
      // Realize one sequence of durations and check the state at every 0.1 s.
      std::vector<std::pair<double, char>> ends;  // (end time, state char)
      double t = rem;
      ends.emplace_back(t, cur.state[link]);
      for (int k = 1; t < 130.0; ++k) {
        const SignalPhase& ph = p.phases[(p.current_phase + k) % p.phases.size()];
        t += ph.min_duration_s + (ph.max_duration_s - ph.min_duration_s) * u(rng);
        ends.emplace_back(t, ph.state[link]);
      }
      for (double tt = 0.0; tt < 120.0; tt += 0.1) {
        if (!isGreenAt(w, tt)) continue;
        char st = 'r';
        for (const auto& [end, c] : ends) {
          if (tt < end) {
            st = c;
            break;
          }
        }
        ASSERT_TRUE(isGreenState(st)) << "trial " << trial << " link " << link << " t " << tt;
      }
    }
  }
}

TEST(SpatForecast, FixedTimeEventsAreExact) {
  const auto w = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 10.0, chanceOpts());
  ASSERT_GE(w.events.size(), 3u);
  EXPECT_TRUE(w.events[0].green);
  for (const auto& e : w.events) {
    EXPECT_DOUBLE_EQ(e.min_end_s, e.max_end_s);
    EXPECT_DOUBLE_EQ(e.likely_end_s, e.min_end_s);
    EXPECT_DOUBLE_EQ(e.confidence, 1.0);
  }
  EXPECT_DOUBLE_EQ(w.events[0].min_end_s, 110.0);
  // The chance-constrained reading of an exact message is the robust one.
  const auto r = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 10.0, opts());
  ASSERT_EQ(w.green.size(), r.green.size());
  for (size_t k = 0; k < r.green.size(); ++k) {
    EXPECT_DOUBLE_EQ(w.green[k].start_s, r.green[k].start_s);
    EXPECT_DOUBLE_EQ(w.green[k].end_s, r.green[k].end_s);
  }
}

TEST(SpatHistory, KeepsTheDurationsOfPhasesSeenToBeginAndEnd) {
  const SpatHistory h = learned(3, 17.0, 25.0);
  const PhaseStats g = h.stats("A", 0);
  EXPECT_EQ(g.n, 3);
  EXPECT_NEAR(g.mean_s, 17.0, 1e-9);
  EXPECT_NEAR(g.var_s2, 0.0, 1e-9);
  EXPECT_EQ(h.stats("A", 2).n, 3);
  EXPECT_NEAR(h.stats("A", 2).mean_s, 25.0, 1e-9);
  EXPECT_EQ(h.stats("A", 0, 20.0).n, 0);  // none lasted longer than 20 s
  EXPECT_EQ(h.stats("A", 0, 17.0).n, 3);  // at the duration it always had, the phase is about to end again
  EXPECT_EQ(h.stats("B", 0).n, 0);
  // The phase running at the first observation began at an unknown time: it gives no duration.
  SpatHistory first;
  first.observe(actuatedProgram(0, 0.0, 0.0), 0.0);
  SignalProgram p = actuatedProgram(0, 0.0, 0.0);
  p.elapsed_known = false;
  SpatHistory unknown;
  unknown.observe(p, 0.0);
  unknown.observe(actuatedProgram(1, 0.0, 0.0), 30.0);
  EXPECT_EQ(unknown.stats("A", 0).n, 0);
}

TEST(SpatForecast, ActuatedEventsBoundTheLikelyEnd) {
  const SpatHistory h = learned(5, 22.0, 14.0);
  const auto w = forecastSignal(actuatedProgram(0, 12.0, 0.1), 0, 0.0, 300.0, 10.0, chanceOpts(200.0), &h);
  ASSERT_GE(w.events.size(), 3u);
  const SpatEvent& g = w.events[0];
  EXPECT_TRUE(g.green);
  EXPECT_NEAR(g.min_end_s, 0.1, 1e-9);   // the next decision
  EXPECT_NEAR(g.max_end_s, 28.0, 1e-9);  // max 40 - 12 spent
  EXPECT_NEAR(g.likely_end_s, 10.0, 1e-9);  // learned: 22 s greens
  EXPECT_GT(g.confidence, 0.0);
  EXPECT_LT(g.confidence, 1.0);
  for (const auto& e : w.events) {
    EXPECT_LE(e.min_end_s, e.likely_end_s);
    EXPECT_LE(e.likely_end_s, e.max_end_s);
  }
  // More cycles seen, the same durations: more confident.
  const SpatHistory h20 = learned(20, 22.0, 14.0);
  const auto w20 = forecastSignal(actuatedProgram(0, 12.0, 0.1), 0, 0.0, 300.0, 10.0, chanceOpts(200.0), &h20);
  EXPECT_GT(w20.events[0].confidence, g.confidence);
}

TEST(SpatForecast, ARunningPhaseAtItsUsualEndIsForecastToEndThere) {
  // The cross green (red for the ego) ended at its minimum, 10 s, in each of 5 cycles; it is at 10 s now.
  const SpatHistory h = learned(5, 10.0, 10.0);
  const auto at_min = forecastSignal(actuatedProgram(2, 10.0, 0.0), 0, 0.0, 300.0, 10.0, chanceOpts(200.0), &h);
  const auto before = forecastSignal(actuatedProgram(2, 9.0, 1.0), 0, 0.0, 300.0, 10.0, chanceOpts(200.0), &h);
  ASSERT_FALSE(at_min.events.empty());
  EXPECT_NEAR(at_min.events[0].likely_end_s, 2.0, 1e-9);  // now, then the 2 s all-red
  EXPECT_GE(at_min.events[0].confidence, before.events[0].confidence);
  ASSERT_FALSE(at_min.green.empty());
  // 2 s + z s with s^2 = s0^2 / 6, s0 = 20 s / sqrt(12): 5.9 s; unknown (nothing seen that long), 18.5 s.
  EXPECT_LT(at_min.green[0].start_s, 6.0);
}

TEST(SpatForecast, ChanceWindowsHoldTheRobustOnesAndGrowWithWhatIsLearned) {
  const SignalProgram p = actuatedProgram(2, 3.0, 7.0);  // cross green (red for the ego), 3 s in
  const auto robust = forecastSignal(p, 0, 0.0, 300.0, 10.0, opts(200.0));
  const auto blind = forecastSignal(p, 0, 0.0, 300.0, 10.0, chanceOpts(200.0));
  const SpatHistory h = learned(10, 10.0, 10.0);  // every green at its minimum
  const auto taught = forecastSignal(p, 0, 0.0, 300.0, 10.0, chanceOpts(200.0), &h);
  auto covered = [](const SignalWindows& big, const SignalWindows& small) {
    for (double t = 0.0; t < 200.0; t += 0.1) {
      if (isGreenAt(small, t) && !isGreenAt(big, t)) return false;
    }
    return true;
  };
  EXPECT_TRUE(covered(blind, robust));
  EXPECT_TRUE(covered(taught, robust));
  auto greenTime = [](const SignalWindows& w) {
    double s = 0.0;
    for (const auto& g : w.green) s += g.end_s - g.start_s;
    return s;
  };
  // Robust: the next green starts in [7 + 2, 27 + 2] and may end at 9 + 10: nothing certain.
  EXPECT_DOUBLE_EQ(greenTime(robust), 0.0);
  EXPECT_GT(greenTime(taught), greenTime(blind));
  // A cycle seen ten times at its minimum: the next green is planned around 9 .. 19 s.
  ASSERT_FALSE(taught.green.empty());
  EXPECT_GE(taught.green[0].start_s, 9.0);
  EXPECT_LE(taught.green[0].end_s, 40.0 + 9.0);
  EXPECT_LT(taught.green[0].start_s, 19.0);
}

TEST(SpatForecast, ToRouteForecastKeepsMatchedSignalsOnceAndSamplesLikeTheDp) {
  auto w = forecastSignal(fixedProgram(0, 10.0), 0, 100.0, 200.0, 10.0, opts());
  w.route_signal_id = 3;
  auto unmatched = w;
  unmatched.route_signal_id = -1;
  auto dup = w;
  dup.green.clear();
  const auto f = toRouteForecast({w, unmatched, dup}, 100.0, 80.0);
  ASSERT_EQ(f.signals.size(), 1u);
  ASSERT_NE(f.find(3), nullptr);
  float rel[2 * eco::dp::kMaxGreenWindows];
  eco::route::relativeGreenWindows(*f.find(3), 180.0, 100.0, eco::dp::kMaxGreenWindows, rel);
  for (int z = 0; z < 80; ++z) EXPECT_EQ(eco::dp::greenAtTime(rel, static_cast<float>(z)), isGreenAt(w, 100.0 + z)) << z;
}

// The windows of w before t_end_s, clipped there.
std::vector<eco::route::GreenWindow> windowsBefore(const SignalWindows& w, double t_end_s) {
  std::vector<eco::route::GreenWindow> out;
  for (const auto& g : w.green) {
    if (g.start_s < t_end_s) out.push_back({g.start_s, std::min(g.end_s, t_end_s)});
  }
  return out;
}

// A short forecast's windows are the long one's before the short one's end, to the bit: the scenario runner
// forecasts each step over the horizon DP's span and the corridor DP's long span only where it solves, and the
// controller reads the step's windows wherever they reach. Fixed-time and actuated programs (the actuated red of
// two phases is merged, the running green held by the car's detector), learned or not, robust and chance, with and
// without the permissive yellow, at the line and far from it.
TEST(SpatForecast, AShortSpanGivesTheLongSpansWindowsUpToItsEnd) {
  std::vector<SignalProgram> programs;
  for (int j = 0; j < 3; ++j) programs.push_back(fixedProgram(j, 1.5 + 7.0 * j));
  for (int j = 0; j < 4; ++j) {
    SignalProgram a = actuatedProgram(j, 3.0 + j, 1.0 + 0.5 * j);
    a.detector_lead_s = {j % 2 == 0 ? 2.5 : 0.0};
    programs.push_back(a);
  }
  const SpatHistory taught = learned(6, 22.0, 15.0);
  int compared = 0;
  for (const SignalProgram& p : programs) {
    for (const SpatHistory* history : {static_cast<const SpatHistory*>(nullptr), &taught}) {
      for (const bool chance : {false, true}) {
        for (const double entry_decel : {0.0, kYellowEntryDecel_mps2}) {
          for (const double distance_m : {8.0, 300.0}) {
            SpatOptions whole = opts(2400.0);
            whole.chance = chance;
            whole.yellow_entry_decel_mps2 = entry_decel;
            const double t_now = 1234.5, v = 12.0;
            const SignalWindows w_whole = forecastSignal(p, 0, t_now, distance_m, v, whole, history);
            for (const double span_s : {1.0, 9.0, 33.3, 81.0, 160.0}) {
              SpatOptions step = whole;
              step.horizon_s = span_s;
              const SignalWindows w_step = forecastSignal(p, 0, t_now, distance_m, v, step, history);
              const auto want = windowsBefore(w_whole, t_now + span_s);
              const std::string where = p.tls_id + " phase " + std::to_string(p.current_phase) + " span " +
                                        std::to_string(span_s) + " at " + std::to_string(distance_m) + " m";
              ASSERT_EQ(w_step.green.size(), want.size()) << where;
              for (size_t k = 0; k < want.size(); ++k) {
                EXPECT_EQ(w_step.green[k].start_s, want[k].start_s) << where << ", window " << k;
                EXPECT_EQ(w_step.green[k].end_s, want[k].end_s) << where << ", window " << k;
              }
              EXPECT_EQ(w_step.state_now, w_whole.state_now);
              EXPECT_EQ(w_step.exact, w_whole.exact);
              ++compared;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 7 * 2 * 2 * 2 * 2 * 5);
}

}  // namespace
}  // namespace eco::cosim
