#include "mpc/leader_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace eco::mpc {

namespace {

constexpr double kStopped_mps = 0.05;      // below this the prediction counts the leader as standing

}  // namespace

LeaderPrediction::LeaderPrediction(const LeaderState& s, double span_s, const LeaderModel& m)
    : state_(s), step_s_(m.step_s) {
  if (!(span_s > 0.0 && span_s <= 3600.0) || !(m.step_s > 0.0 && m.step_s <= 1.0) || !(m.accel_decay_s > 0.0) ||
      !(m.restart_accel_mps2 > 0.0) || !(s.speed_cap_mps > 0.0) || !std::isfinite(s.gap_m) ||
      !std::isfinite(s.speed_mps) || !std::isfinite(s.accel_mps2)) {
    throw std::invalid_argument("LeaderPrediction: span " + std::to_string(span_s) + " s, cap " +
                                std::to_string(s.speed_cap_mps) + " m/s, gap " + std::to_string(s.gap_m) +
                                " m: expected a span in (0, 3600], a positive cap and model, finite state");
  }
  const int n = static_cast<int>(std::ceil(span_s / step_s_)) + 1;
  pos_m_.resize(n);
  v_mps_.resize(n);
  double x = s.gap_m;
  double v = std::clamp(s.speed_mps, 0.0, s.speed_cap_mps);
  bool stopped = v < kStopped_mps && s.accel_mps2 <= 0.0;
  pos_m_[0] = x;
  v_mps_[0] = v;
  for (int i = 1; i < n; ++i) {
    const double t = i * step_s_;
    double a = s.accel_mps2 * std::exp(-t / m.accel_decay_s);
    if (stopped) a = t - step_s_ >= s.release_s - 1e-9 ? m.restart_accel_mps2 : 0.0;
    const double v_next = std::clamp(v + a * step_s_, 0.0, s.speed_cap_mps);
    x += 0.5 * (v + v_next) * step_s_;
    v = v_next;
    // Once standing, the leader waits for its release (its measured deceleration says nothing more).
    if (!stopped && v < kStopped_mps) {
      stopped = true;
      v = 0.0;
    }
    pos_m_[i] = x;
    v_mps_[i] = v;
  }
}

double LeaderPrediction::position_m(double t_s) const {
  const double u = std::clamp(t_s / step_s_, 0.0, static_cast<double>(pos_m_.size() - 1));
  const size_t i = std::min(static_cast<size_t>(u), pos_m_.size() - 2);
  const double f = u - static_cast<double>(i);
  return pos_m_[i] + f * (pos_m_[i + 1] - pos_m_[i]);
}

double LeaderPrediction::speed_mps(double t_s) const {
  const double u = std::clamp(t_s / step_s_, 0.0, static_cast<double>(v_mps_.size() - 1));
  return v_mps_[std::min(static_cast<size_t>(std::lround(u)), v_mps_.size() - 1)];
}

double LeaderPrediction::timeAt(double y_m) const {
  if (y_m <= pos_m_[0]) return (y_m - pos_m_[0]) / std::max(state_.speed_mps, kBackwardSpeed_mps);
  if (y_m > pos_m_.back()) return kLeaderNever_s;
  const auto it = std::lower_bound(pos_m_.begin(), pos_m_.end(), y_m);  // positions never decrease
  const size_t i = static_cast<size_t>(it - pos_m_.begin());
  const double dx = pos_m_[i] - pos_m_[i - 1];
  const double f = dx > 0.0 ? (y_m - pos_m_[i - 1]) / dx : 1.0;
  return (static_cast<double>(i - 1) + f) * step_s_;
}

}  // namespace eco::mpc
