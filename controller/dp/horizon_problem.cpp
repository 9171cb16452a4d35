#include "dp/horizon_problem.hpp"

#include <stdexcept>
#include <string>

namespace eco::dp {

namespace {

void requireSize(size_t got, size_t want, const char* field, int station) {
  if (got != want) {
    throw std::invalid_argument("HorizonProblem (station " + std::to_string(station) + ") " + field + ": size " +
                                std::to_string(got) + ", expected " + std::to_string(want));
  }
}

}  // namespace

void HorizonProblem::validate() const {
  if (n_steps < 1 || n_steps > grid.n_steps) {
    throw std::invalid_argument("HorizonProblem (station " + std::to_string(start_station) + ") n_steps " +
                                std::to_string(n_steps) + ": expected 1 .. " + std::to_string(grid.n_steps));
  }
  const size_t n = static_cast<size_t>(n_steps);
  requireSize(v_max_mps.size(), n + 1, "v_max_mps", start_station);
  requireSize(v_min_mps.size(), n + 1, "v_min_mps", start_station);
  requireSize(grade_rad.size(), n, "grade_rad", start_station);
  requireSize(end_feature.size(), n, "end_feature", start_station);
  requireSize(green_windows.size(), n * kGreenWindowFloats, "green_windows", start_station);
  requireSize(terminal_cost.size(), static_cast<size_t>(grid.nStates()), "terminal_cost", start_station);
  if (!(gamma >= 0.0f && gamma <= 1.0f) || !(accel_min_mps2 < 0.0f && accel_max_mps2 > 0.0f)) {
    throw std::invalid_argument("HorizonProblem (station " + std::to_string(start_station) +
                                "): expected gamma in [0, 1], accel_min < 0 < accel_max");
  }
  if (!(snap_fraction > 0.0f && snap_fraction <= 0.5f)) {
    throw std::invalid_argument("HorizonProblem snap_fraction: expected (0, 0.5]");
  }
  for (std::uint8_t f : end_feature) {
    if (f > 2) throw std::invalid_argument("HorizonProblem end_feature: expected 0, 1 or 2");
  }
  for (size_t k = 0; k < n; ++k) {
    const float* w = windows(static_cast<int>(k));
    for (int i = 0; i < kGreenWindowFloats; i += 2) {
      const bool sorted = i == 0 || w[i] >= w[i - 1] || w[i] == w[i + 1];
      if (!(w[i] <= w[i + 1]) || !sorted) {
        throw std::invalid_argument("HorizonProblem (station " + std::to_string(start_station) + ") green_windows of step " +
                                    std::to_string(k) + ": expected sorted [start, end) pairs with start <= end");
      }
    }
  }
}

}  // namespace eco::dp
