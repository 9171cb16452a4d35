#pragma once
// What each signal did earlier in the run: the durations of its phases as they were seen, so the SPaT forecast
// of an actuated program can say how long a phase likely lasts (spat_forecast.hpp), not only its min and max.
//
// observe() is called with a signal's live program (every step, or as often as the program is read): when the
// running phase differs from the last one seen, the last one has ended, and its duration (from its start, known
// when the phase was seen to begin, or from the bridge's elapsed time) is kept. The kKeep latest durations of
// each phase are kept; a phase whose start was not seen (the one running at the first observation) gives none.
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "cosim/traffic_sim.hpp"

namespace eco::cosim {

// Mean and spread of what a phase lasted, over the durations seen that exceed a given time in phase.
struct PhaseStats {
  int n = 0;             // durations counted
  double mean_s = 0.0;   // their mean
  double var_s2 = 0.0;   // their (population) variance
};

class SpatHistory {
 public:
  static constexpr int kKeep = 20;
  // A duration seen counts for a running phase that has lasted up to this much longer (s): the phase that
  // always ended at its minimum is, at its minimum, about to end again, not unknown.
  static constexpr double kSameDuration_s = 0.5;

  void observe(const SignalProgram& program, double t_now_s);
  // The durations of `phase` of signal tls_id seen to be at least at_least_s, to kSameDuration_s (the time
  // already spent in it when it runs; 0 for a coming phase). n = 0 when none.
  PhaseStats stats(const std::string& tls_id, int phase, double at_least_s = 0.0) const;

 private:
  struct Signal {
    int phase = -1;
    double start_s = 0.0;
    bool start_known = false;
    std::map<int, std::deque<double>> durations;  // phase -> latest durations, oldest first
  };
  std::map<std::string, Signal> signals_;
};

}  // namespace eco::cosim
