#include "dp/table_slots.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace eco::dp {

namespace {

// The same limits to the bit: a table built for one serves the other.
bool sameStepLimits(const StepLimits& a, const StepLimits& b) {
  return a.grade_rad == b.grade_rad && a.v_min_next_mps == b.v_min_next_mps && a.v_max_next_mps == b.v_max_next_mps &&
         a.end_feature == b.end_feature && a.gamma == b.gamma && a.accel_min_mps2 == b.accel_min_mps2 &&
         a.accel_max_mps2 == b.accel_max_mps2 && a.snap == b.snap;
}

}  // namespace

TableSlots::TableSlots(int capacity, int n_v) : slots_(static_cast<size_t>(capacity)), n_v_(n_v) {
  if (capacity < 1 || n_v < 1) throw std::invalid_argument("TableSlots: capacity and n_v must be >= 1");
  for (Slot& s : slots_) s.built.assign(static_cast<size_t>(n_v), 0);
}

void TableSlots::begin() { ++call_; }

int TableSlots::assign(const StepLimits& lim, const ReachBox& box, std::uint8_t* build) {
  Slot* hit = nullptr;
  Slot* oldest = nullptr;  // a free slot first (last_call 0), else the least recently used of earlier calls
  for (Slot& s : slots_) {
    if (s.last_call != 0 && sameStepLimits(s.lim, lim)) hit = &s;
    if (s.last_call != call_ && (!oldest || s.last_call < oldest->last_call)) oldest = &s;
  }
  if (!hit) {
    if (!oldest) {
      throw std::length_error("TableSlots: all " + std::to_string(slots_.size()) + " slots are in use by this call");
    }
    hit = oldest;
    hit->lim = lim;
    std::fill(hit->built.begin(), hit->built.end(), 0);
  }
  hit->last_call = call_;
  for (int iv = 0; iv < n_v_; ++iv) {
    build[iv] = box.hasSpeed(iv) && !hit->built[iv] ? 1 : 0;
    if (build[iv]) hit->built[iv] = 1;
  }
  return static_cast<int>(hit - slots_.data());
}

}  // namespace eco::dp
