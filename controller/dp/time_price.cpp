#include "dp/time_price.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace eco::dp {
namespace {

// Bisection steps on [0, 1]: gamma to 1/4096, below the 0.01 a user would type.
constexpr int kBisections = 12;

double openTripTime_s(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                      DpSettings settings, const CorridorOptions& opt, double gamma) {
  settings.gamma = static_cast<float>(gamma);
  const double t_s = CorridorDp(route, grid, vp, settings, opt).openPlanTime_s(0, 0.0f);
  if (!std::isfinite(t_s)) {
    throw std::runtime_error("time price: route '" + route.name + "' has no open-road trip from rest at gamma " +
                             std::to_string(gamma));
  }
  return t_s;
}

}  // namespace

TimePrice calibrateTimePrice(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
                             const DpSettings& settings, const CorridorOptions& opt, double slack) {
  if (!(std::isfinite(slack) && slack >= 0.0 && slack <= 10.0)) {
    throw std::invalid_argument("time price: slack " + std::to_string(slack) + ": expected a share in [0, 10]");
  }
  TimePrice out;
  out.t_min_s = openTripTime_s(route, horizon_grid, vp, settings, opt, 0.0);
  out.t_open_s = out.t_min_s;
  const double target_s = (1.0 + slack) * out.t_min_s;
  const double t_one_s = openTripTime_s(route, horizon_grid, vp, settings, opt, 1.0);
  if (t_one_s <= target_s) return {1.0, out.t_min_s, t_one_s};
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double t_s = openTripTime_s(route, horizon_grid, vp, settings, opt, mid);
    if (t_s <= target_s) {
      lo = mid;
      out.t_open_s = t_s;
    } else {
      hi = mid;
    }
  }
  out.gamma = lo;
  return out;
}

}  // namespace eco::dp
