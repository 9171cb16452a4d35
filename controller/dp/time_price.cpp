#include "dp/time_price.hpp"

#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "dp/cache_file.hpp"
#include "dp/route_dp.hpp"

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

constexpr const char* kCacheHeader = "ecodrive time price 1";

std::uint64_t timePriceKey(const route::Route& route, const GridSpec& horizon_grid, const model::VehicleParams& vp,
                           DpSettings settings, const CorridorOptions& opt, double slack) {
  Fnv f;
  f.add(kCacheHeader, std::char_traits<char>::length(kCacheHeader));
  f.addRoute(route);
  GridSpec g = horizon_grid;
  g.n_steps = 0;  // the corridor DP takes the grid's axes, not the horizon
  f.add(&g, sizeof(g));
  f.add(&vp, sizeof(vp));
  settings.gamma = 0.0f;  // the one setting calibrated
  f.add(&settings, sizeof(settings));
  f.add(&opt, sizeof(opt));
  f.add(&slack, sizeof(slack));
  return f.h;
}

// The cached price at path under key; false where the file is missing, of another key or not whole.
bool readCachedPrice(const std::string& path, std::uint64_t key, TimePrice* out) {
  std::ifstream in(path);
  std::string header, hex_key, gamma, t_min, t_open;
  if (!std::getline(in, header) || header != kCacheHeader || !(in >> hex_key >> gamma >> t_min >> t_open)) return false;
  char expected[20];
  std::snprintf(expected, sizeof expected, "%016" PRIx64, key);
  if (hex_key != expected) return false;
  try {
    *out = TimePrice{std::stod(gamma), std::stod(t_min), std::stod(t_open)};
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

void writeCachedPrice(const std::string& dir, const std::string& path, std::uint64_t key, const TimePrice& tp) {
  makeDirs(dir);
  const std::string tmp = path + ".partial" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  // %a: the doubles exactly, so a run from the cache prices time as the calibrating run did
  const bool written = f && std::fprintf(f, "%s\n%016" PRIx64 " %a %a %a\n", kCacheHeader, key, tp.gamma,
                                         tp.t_min_s, tp.t_open_s) > 0;
  const bool closed = f && std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    std::fprintf(stderr, "time price: could not write the cache file %s (continuing)\n", path.c_str());
  }
}

}  // namespace

TimePrice loadOrCalibrateTimePrice(const route::Route& route, const GridSpec& horizon_grid,
                                   const model::VehicleParams& vp, const DpSettings& settings,
                                   const CorridorOptions& opt, double slack, const std::string& cache_dir) {
  const std::string dir = cache_dir.empty() ? defaultCacheDir() : cache_dir;
  const std::uint64_t key = timePriceKey(route, horizon_grid, vp, settings, opt, slack);
  char name[48];
  std::snprintf(name, sizeof name, "/time_price_%016" PRIx64 ".txt", key);
  const std::string path = dir + name;
  TimePrice tp;
  if (readCachedPrice(path, key, &tp)) return tp;
  tp = calibrateTimePrice(route, horizon_grid, vp, settings, opt, slack);
  writeCachedPrice(dir, path, key, tp);
  return tp;
}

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
