#include "cosim/spat_history.hpp"

#include <algorithm>

namespace eco::cosim {

void SpatHistory::observe(const SignalProgram& program, double t_now_s) {
  Signal& s = signals_[program.tls_id];
  if (s.phase == program.current_phase) return;
  // The new phase began elapsed_in_phase_s ago when the bridge knows it, else now (first seen now).
  const double began_s = program.elapsed_known ? t_now_s - program.elapsed_in_phase_s : t_now_s;
  if (s.phase >= 0 && s.start_known) {
    std::deque<double>& d = s.durations[s.phase];
    d.push_back(began_s - s.start_s);
    if (static_cast<int>(d.size()) > kKeep) d.pop_front();
  }
  // The first phase seen may have begun long before: its start is known only when the bridge says so.
  s.start_known = s.phase >= 0 || program.elapsed_known;
  s.phase = program.current_phase;
  s.start_s = began_s;
}

PhaseStats SpatHistory::stats(const std::string& tls_id, int phase, double at_least_s) const {
  PhaseStats st;
  const auto it = signals_.find(tls_id);
  if (it == signals_.end()) return st;
  const auto d = it->second.durations.find(phase);
  if (d == it->second.durations.end()) return st;
  double sum = 0.0, sq = 0.0;
  for (double x : d->second) {
    if (x < at_least_s - kSameDuration_s) continue;
    ++st.n;
    sum += x;
    sq += x * x;
  }
  if (st.n == 0) return st;
  st.mean_s = sum / st.n;
  st.var_s2 = std::max(0.0, sq / st.n - st.mean_s * st.mean_s);
  return st;
}

}  // namespace eco::cosim
