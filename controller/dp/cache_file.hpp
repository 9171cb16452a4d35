#pragma once
// What the cached results of the DP (the route DP's table, the calibrated time price) share: the FNV-1a hash
// of the inputs a result depends on, its key, and the cache folder made on demand.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "route/route.hpp"

namespace eco::dp {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void addVec(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    add(&n, sizeof(n));
    add(v.data(), v.size() * sizeof(T));
  }
  // The route as the DPs see it: its step, limits, grades and features (not its name).
  void addRoute(const route::Route& route) {
    add(&route.dd_m, sizeof(route.dd_m));
    addVec(route.v_max_mps);
    addVec(route.v_min_mps);
    addVec(route.grade_rad);
    addVec(route.feature);
  }
};

// Creates dir and its parents as needed (errors show when the file is written).
void makeDirs(const std::string& dir);

}  // namespace eco::dp
