#pragma once
// Transition tables kept from solve to solve, one per set of step limits, as cpu-parallel keeps its rows:
// which kept table (slot) each step of a call reads and which of its speed rows the call must build first.
// A step whose limits an earlier solve met reads that table and builds only the rows of its reach box that
// the table lacks (a receding horizon's next solve shares 19 of its 20 steps' limits with the last); new
// limits take a free slot, else the one least recently used by earlier calls, never one this call uses.
// The CUDA backend keeps its tables on the device this way.
#include <cstdint>
#include <vector>

#include "dp/reach.hpp"
#include "dp/transition.hpp"

namespace eco::dp {

class TableSlots {
 public:
  TableSlots(int capacity, int n_v);
  int capacity() const { return static_cast<int>(slots_.size()); }
  // Starts a call (a batch of solves): the slots it assigns stay its own until the next begin().
  void begin();
  // The slot of step limits lim for the speeds of box; build (n_v bytes) gets 1 for each speed row that the
  // caller must build into the slot before the call reads it, 0 elsewhere. Throws std::length_error when
  // every slot is this call's already.
  int assign(const StepLimits& lim, const ReachBox& box, std::uint8_t* build);

 private:
  struct Slot {
    StepLimits lim{};
    std::vector<std::uint8_t> built;  // per speed row
    std::uint64_t last_call = 0;      // 0: holds no table
  };
  std::vector<Slot> slots_;
  std::uint64_t call_ = 0;
  int n_v_;
};

}  // namespace eco::dp
