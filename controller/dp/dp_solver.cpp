#include "dp/dp_solver.hpp"

#include <stdexcept>
#include <string>

namespace eco::dp {

void DpSolver::solveBatch(const std::vector<HorizonProblem>& problems, std::vector<Policy>* out) {
  out->resize(problems.size());
  for (size_t i = 0; i < problems.size(); ++i) solveInto(problems[i], &(*out)[i]);
}

void DpSolver::checkHostLayer(int k) {
  if (k < -1) {
    throw std::invalid_argument("DpSolver::setHostLayer(" + std::to_string(k) + "): expected a position >= 0 or -1");
  }
}

}  // namespace eco::dp
