#include "dp/route_dp.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "dp/cache_file.hpp"
#include "dp/transition.hpp"

namespace eco::dp {

namespace {

// Cache file: magic, key, dims[3], soc_target, the value table, then the FNV-1a hash of the table (format 3).
constexpr char kMagic[8] = {'E', 'C', 'O', 'R', 'D', 'P', '4', '\0'};

std::uint64_t payloadHash(const std::vector<float>& value) {
  Fnv f;
  f.add(value.data(), value.size() * sizeof(float));
  return f.h;
}

// The route DP's feature of a station: stop signs only (signals are open without SPaT).
std::uint8_t routeFeature(const route::Route& r, int s) {
  return r.feature[s] == route::Feature::kStopSign ? kEndStopSign : kEndNone;
}

}  // namespace

float socPrice(const model::VehicleParams& vp, const DpSettings& settings, float soc, float correction_efficiency) {
  const float pack_energy_j = vp.bat_capacity_as * model::lookup(vp.bat_ocv_v, soc);
  return settings.gamma * pack_energy_j / (vp.fuel_lhv_j_per_g * correction_efficiency);
}

std::uint64_t routeDpKey(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                         const DpSettings& settings, float soc_target, float soc_price) {
  Fnv f;
  f.addRoute(route);
  GridSpec g = grid;
  g.n_steps = 0;  // the horizon length does not enter the route DP
  f.add(&g, sizeof(g));
  f.add(&vp, sizeof(vp));
  f.add(&settings, sizeof(settings));
  f.add(&soc_target, sizeof(soc_target));
  if (soc_price > 0.0f) f.add(&soc_price, sizeof(soc_price));  // keys of threshold-end values stay as they were
  return f.h;
}

RouteValue solveRouteDp(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                        const DpSettings& settings, float soc_target, float soc_price) {
  route.validate();
  if (std::fabs(route.dd_m - grid.dd_m) > 1e-6f) {
    throw std::invalid_argument("route DP: route '" + route.name + "' dd_m " + std::to_string(route.dd_m) +
                                " differs from the grid's " + std::to_string(grid.dd_m));
  }
  const auto t0 = std::chrono::steady_clock::now();
  RouteValue rv;
  rv.n_stations = route.stations();
  rv.n_v = grid.n_v;
  rv.n_soc = grid.n_soc;
  rv.soc_target = soc_target;
  rv.key = routeDpKey(route, grid, vp, settings, soc_target, soc_price);
  const int nvs = grid.nVSoc();
  rv.value.assign(static_cast<size_t>(rv.n_stations) * nvs, kInfeasibleCost);
  // (v, xi) tables as time-less J rows: the horizon functions with a one-node time axis.
  GridSpec g1 = grid;
  g1.n_t = 1;
  const int last = rv.n_stations - 1;
  {
    float* v_end = rv.value.data() + static_cast<size_t>(last) * nvs;
    for (int iv = 0; iv < grid.n_v; ++iv) {
      for (int isoc = 0; isoc < grid.n_soc; ++isoc) {
        const bool neutral = grid.soc(isoc) >= soc_target - 0.5f * grid.dsoc;  // SoC neutrality
        v_end[iv * grid.n_soc + isoc] =
            soc_price > 0.0f ? soc_price * (soc_target - grid.soc(isoc)) : (neutral ? 0.0f : kPenalty);
      }
    }
  }
  const int nc = grid.nControls();
  std::vector<Transition> table(static_cast<size_t>(grid.n_v) * nc);
  bool progress = false;
  for (int s = last - 1; s >= 0; --s) {
    const float* v_next = rv.value.data() + static_cast<size_t>(s + 1) * nvs;
    float* v_here = rv.value.data() + static_cast<size_t>(s) * nvs;
    const StepLimits lim = stepLimitsFor(settings, route.grade_rad[s], route.v_min_mps[s + 1], route.v_max_mps[s + 1],
                                         routeFeature(route, s + 1));
#pragma omp parallel if (static_cast <double>(nvs) * nc >= 2.0e5)
    {
#pragma omp for schedule(static)
      for (int e = 0; e < grid.n_v * nc; ++e) {
        const int iv = e / nc, c = e % nc;
        table[e] = evalTransition(vp, grid, lim, grid.v(iv), grid.tEng(c / grid.n_tb), grid.tBsg(c % grid.n_tb));
      }
#pragma omp for schedule(dynamic, 4)
      for (int pair = 0; pair < nvs; ++pair) {
        const int iv = pair / grid.n_soc, isoc = pair % grid.n_soc;
        float best = kInfeasibleCost;
        for (int c = 0; c < nc; ++c) {
          const Transition& tr = table[static_cast<size_t>(iv) * nc + c];
          if (!tr.feasible) continue;
          float soc_next = 0.0f;
          AxisPos ps;
          if (!socTransition(vp, grid, grid.soc(isoc), tr.bat_power_w, tr.dt_s, lim.snap, &soc_next, &ps)) continue;
          const float f = tr.stage_cost + bilerp(v_next, cellRows(g1, tr.iv_next, tr.fv_next, ps.i, ps.f), 0);
          if (f < best) best = f;
        }
        v_here[pair] = best;
      }
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el > 1.0 && (s % 10 == 0 || s == 0)) {
      std::fprintf(stderr, "\rroute DP '%s': station %d of %d left, %.1f s", route.name.c_str(), s, rv.n_stations, el);
      progress = true;
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  return rv;
}

std::string defaultCacheDir() {
  if (const char* d = std::getenv("ECO_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/ecodrive";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/ecodrive";
  return "ecodrive-cache";
}

RouteValue loadOrSolveRouteDp(const route::Route& route, const GridSpec& grid, const model::VehicleParams& vp,
                              const DpSettings& settings, float soc_target, const std::string& cache_dir,
                              float soc_price) {
  const std::string dir = cache_dir.empty() ? defaultCacheDir() : cache_dir;
  const std::uint64_t key = routeDpKey(route, grid, vp, settings, soc_target, soc_price);
  char name[64];
  std::snprintf(name, sizeof(name), "/route_dp_%016llx.bin", static_cast<unsigned long long>(key));
  const std::string path = dir + name;
  {
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    std::uint64_t k = 0;
    std::int32_t dims[3] = {};
    float target = 0.0f;
    if (in.read(magic, 8) && std::memcmp(magic, kMagic, 8) == 0 && in.read(reinterpret_cast<char*>(&k), sizeof(k)) &&
        k == key && in.read(reinterpret_cast<char*>(dims), sizeof(dims)) &&
        in.read(reinterpret_cast<char*>(&target), sizeof(target)) && dims[0] == route.stations() &&
        dims[1] == grid.n_v && dims[2] == grid.n_soc) {
      RouteValue rv;
      rv.n_stations = dims[0];
      rv.n_v = dims[1];
      rv.n_soc = dims[2];
      rv.soc_target = target;
      rv.key = key;
      rv.value.resize(static_cast<size_t>(rv.n_stations) * rv.n_v * rv.n_soc);
      std::uint64_t stored = 0;
      if (in.read(reinterpret_cast<char*>(rv.value.data()), rv.value.size() * sizeof(float)) &&
          in.read(reinterpret_cast<char*>(&stored), sizeof(stored)) && stored == payloadHash(rv.value)) {
        return rv;
      }
      std::fprintf(stderr, "route DP: the cache file %s is corrupt (short, or its checksum does not match): recomputing\n",
                   path.c_str());
    }
  }
  RouteValue rv = solveRouteDp(route, grid, vp, settings, soc_target, soc_price);
  makeDirs(dir);
  // Written aside and renamed: a reader (a parallel sweep run) never sees a half-written file.
  const std::string tmp = path + ".partial" + std::to_string(::getpid());
  std::ofstream out(tmp, std::ios::binary);
  const std::int32_t dims[3] = {rv.n_stations, rv.n_v, rv.n_soc};
  out.write(kMagic, 8);
  out.write(reinterpret_cast<const char*>(&rv.key), sizeof(rv.key));
  out.write(reinterpret_cast<const char*>(dims), sizeof(dims));
  out.write(reinterpret_cast<const char*>(&rv.soc_target), sizeof(rv.soc_target));
  out.write(reinterpret_cast<const char*>(rv.value.data()), rv.value.size() * sizeof(float));
  const std::uint64_t hash = payloadHash(rv.value);
  out.write(reinterpret_cast<const char*>(&hash), sizeof(hash));
  out.close();
  if (!out || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    std::fprintf(stderr, "route DP: could not write the cache file %s (continuing)\n", path.c_str());
  }
  return rv;
}

}  // namespace eco::dp
