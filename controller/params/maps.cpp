#include "params/maps.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "params/csv_table.hpp"

namespace eco::params {
namespace {

using Curve = std::vector<std::pair<double, double>>;  // (x, y), x strictly ascending

// Piecewise-linear interpolation on curve c, clamped at both ends.
double interpClamped(const Curve& c, double x) {
  if (x <= c.front().first) return c.front().second;
  if (x >= c.back().first) return c.back().second;
  const auto hi = std::upper_bound(c.begin(), c.end(), x, [](double v, const auto& pt) { return v < pt.first; });
  const auto lo = hi - 1;
  const double f = (x - lo->first) / (hi->first - lo->first);
  return lo->second + f * (hi->second - lo->second);
}

// Piecewise-linear interpolation with linear extrapolation through the two end points on each side.
double interpExtrapolated(const Curve& c, double x) {
  if (c.size() < 2) return c.front().second;
  if (x < c.front().first || x > c.back().first) {
    const auto& a = x < c.front().first ? c[0] : c[c.size() - 2];
    const auto& b = x < c.front().first ? c[1] : c[c.size() - 1];
    return a.second + (x - a.first) * (b.second - a.second) / (b.first - a.first);
  }
  return interpClamped(c, x);
}

// Sorts by x and averages the y of equal x, so that the curve is strictly ascending in x.
Curve makeCurve(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  Curve out;
  std::size_t i = 0;
  while (i < pts.size()) {
    std::size_t j = i;
    double sum = 0.0;
    while (j < pts.size() && pts[j].first == pts[i].first) sum += pts[j++].second;
    out.emplace_back(pts[i].first, sum / static_cast<double>(j - i));
    i = j;
  }
  return out;
}

Curve curveOf(const CsvTable& t, const std::string& xcol, const std::string& ycol) {
  const auto& x = t.column(xcol);
  const auto& y = t.column(ycol);
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < t.rows(); ++i) pts.emplace_back(x[i], y[i]);
  Curve c = makeCurve(pts);
  if (c.size() < 2) throw std::runtime_error(t.path() + ": column '" + xcol + "' needs at least two distinct values");
  return c;
}

void requireColumnRange(const CsvTable& t, const std::string& col, double lo, double hi, const std::string& what) {
  const auto& v = t.column(col);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < lo || v[i] > hi) {
      throw std::runtime_error(t.path() + ":" + std::to_string(t.lineOfRow(i)) + ": " + col + " = " +
                               std::to_string(v[i]) + ", expected " + what);
    }
  }
}

template <int N>
void setAxis(model::Table1D<N>* t, double x0, double x1) {
  t->x0 = static_cast<float>(x0);
  t->dx = static_cast<float>((x1 - x0) / (N - 1));
}

}  // namespace

void fillEngineMaps(const EngineMapSpec& spec, model::VehicleParams* p) {
  const CsvTable pts = CsvTable::read(spec.fuel_points_csv);
  requireColumnRange(pts, "speed_radps", 1.0, 1500.0, "a crank speed in (1, 1500] rad/s");
  requireColumnRange(pts, "torque_Nm", 0.0, 2000.0, "a brake torque in [0, 2000] N m");
  requireColumnRange(pts, "fuel_rate_g_per_s", 1e-6, 100.0, "a fuel rate in (0, 100] g/s");
  const double scale = spec.displacement_l / spec.source_displacement_l;

  // One fuel-vs-torque curve per measured speed line (the packages hold rpm as integers per line).
  std::map<double, std::vector<std::pair<double, double>>> lines;
  const auto& w = pts.column("speed_radps");
  const auto& trq = pts.column("torque_Nm");
  const auto& fuel = pts.column("fuel_rate_g_per_s");
  for (std::size_t i = 0; i < pts.rows(); ++i) lines[w[i]].emplace_back(trq[i] * scale, fuel[i] * scale);
  std::vector<double> line_w;
  std::vector<Curve> line_fuel;
  Curve wot;
  for (auto& [speed, v] : lines) {
    Curve c = makeCurve(v);
    if (c.size() < 2) {
      throw std::runtime_error(spec.fuel_points_csv + ": speed line " + std::to_string(speed) +
                               " rad/s has fewer than two distinct torques, cannot grid it");
    }
    line_w.push_back(speed);
    wot.emplace_back(speed, c.back().first);
    line_fuel.push_back(std::move(c));
  }
  if (line_w.size() < 2) throw std::runtime_error(spec.fuel_points_csv + ": fewer than two measured speed lines");

  auto fuelAt = [&](double speed, double torque) {
    if (speed <= line_w.front()) return interpExtrapolated(line_fuel.front(), torque);
    if (speed >= line_w.back()) return interpExtrapolated(line_fuel.back(), torque);
    const std::size_t k = std::upper_bound(line_w.begin(), line_w.end(), speed) - line_w.begin();
    const double f = (speed - line_w[k - 1]) / (line_w[k] - line_w[k - 1]);
    return (1.0 - f) * interpExtrapolated(line_fuel[k - 1], torque) + f * interpExtrapolated(line_fuel[k], torque);
  };

  double wot_max = 0.0;
  for (const auto& pt : wot) wot_max = std::max(wot_max, pt.second);
  auto& map = p->eng_fuel_rate_gps;
  constexpr int kNx = model::kEngSpeedPts, kNy = model::kEngTorquePts;
  map.x0 = static_cast<float>(spec.map_speed_min_radps);
  map.dx = static_cast<float>((spec.map_speed_max_radps - spec.map_speed_min_radps) / (kNx - 1));
  map.y0 = 0.0f;
  map.dy = static_cast<float>(std::ceil(wot_max) / (kNy - 1));
  setAxis(&p->eng_max_torque_nm, spec.map_speed_min_radps, spec.map_speed_max_radps);
  setAxis(&p->eng_closed_throttle_torque_nm, spec.map_speed_min_radps, spec.map_speed_max_radps);

  const CsvTable ct = CsvTable::read(spec.closed_throttle_csv);
  requireColumnRange(ct, "closed_throttle_torque_Nm", -1000.0, 0.0, "a motoring torque <= 0 N m");
  const Curve ct_curve = curveOf(ct, "speed_radps", "closed_throttle_torque_Nm");
  const double ct_scale = spec.displacement_l / spec.ct_source_displacement_l;

  for (int i = 0; i < kNx; ++i) {
    const double speed = map.x(i);
    p->eng_max_torque_nm.y[i] = static_cast<float>(interpClamped(wot, speed));
    p->eng_closed_throttle_torque_nm.y[i] = static_cast<float>(ct_scale * interpClamped(ct_curve, speed));
    for (int j = 0; j < kNy; ++j) {
      const double f = fuelAt(speed, map.y(j));
      if (!std::isfinite(f)) throw std::runtime_error(spec.fuel_points_csv + ": gridded fuel map is not finite");
      map.at(i, j) = static_cast<float>(std::max(f, 0.0));
    }
  }
}

void fillBsgMaps(const BsgMapSpec& spec, model::VehicleParams* p) {
  const CsvTable lim = CsvTable::read(spec.torque_limits_csv);
  requireColumnRange(lim, "max_motor_torque_Nm", 0.0, 1000.0, "a motoring torque limit >= 0 N m");
  requireColumnRange(lim, "max_generator_torque_Nm", -1000.0, 0.0, "a generating torque limit <= 0 N m");
  const Curve t_max = curveOf(lim, "speed_radps", "max_motor_torque_Nm");
  const Curve t_min = curveOf(lim, "speed_radps", "max_generator_torque_Nm");

  const CsvTable eff = CsvTable::read(spec.efficiency_csv);
  requireColumnRange(eff, "efficiency", 0.0, 1.0, "an efficiency in [0, 1]");
  // The source map is rectilinear (uniform speed, non-uniform torque axis): index it by (speed, torque).
  const auto& ew = eff.column("speed_radps");
  const auto& et = eff.column("torque_Nm");
  const auto& ee = eff.column("efficiency");
  std::vector<double> ws(ew.begin(), ew.end()), ts(et.begin(), et.end());
  std::sort(ws.begin(), ws.end());
  ws.erase(std::unique(ws.begin(), ws.end()), ws.end());
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  if (ws.size() * ts.size() != eff.rows() || ws.size() < 2 || ts.size() < 2) {
    throw std::runtime_error(spec.efficiency_csv + ": expected a full rectangular speed x torque grid, got " +
                             std::to_string(eff.rows()) + " rows for " + std::to_string(ws.size()) + " speeds x " +
                             std::to_string(ts.size()) + " torques");
  }
  std::vector<double> grid(ws.size() * ts.size(), -1.0);
  for (std::size_t r = 0; r < eff.rows(); ++r) {
    const std::size_t i = std::lower_bound(ws.begin(), ws.end(), ew[r]) - ws.begin();
    const std::size_t j = std::lower_bound(ts.begin(), ts.end(), et[r]) - ts.begin();
    grid[i * ts.size() + j] = ee[r];
  }
  if (std::find(grid.begin(), grid.end(), -1.0) != grid.end()) {
    throw std::runtime_error(spec.efficiency_csv + ": speed x torque grid has a missing point");
  }
  auto locateAxis = [](const std::vector<double>& ax, double x, std::size_t* k, double* f) {
    x = std::clamp(x, ax.front(), ax.back());
    std::size_t i = std::upper_bound(ax.begin(), ax.end(), x) - ax.begin();
    i = std::clamp<std::size_t>(i, 1, ax.size() - 1);
    *k = i - 1;
    *f = (x - ax[i - 1]) / (ax[i] - ax[i - 1]);
  };
  auto effAt = [&](double speed, double torque) {
    std::size_t i, j;
    double fx, fy;
    locateAxis(ws, speed, &i, &fx);
    locateAxis(ts, torque, &j, &fy);
    const std::size_t n = ts.size();
    const double a = grid[i * n + j] + fy * (grid[i * n + j + 1] - grid[i * n + j]);
    const double b = grid[(i + 1) * n + j] + fy * (grid[(i + 1) * n + j + 1] - grid[(i + 1) * n + j]);
    return a + fx * (b - a);
  };

  constexpr int kNx = model::kBsgSpeedPts, kNy = model::kBsgTorquePts;
  setAxis(&p->bsg_max_torque_nm, 0.0, spec.max_speed_radps);
  setAxis(&p->bsg_min_torque_nm, 0.0, spec.max_speed_radps);
  double peak_nm = 0.0;
  for (int i = 0; i < kNx; ++i) {
    const double src_w = p->bsg_max_torque_nm.x(i) / spec.speed_scale;
    p->bsg_max_torque_nm.y[i] = static_cast<float>(spec.torque_scale * interpClamped(t_max, src_w));
    p->bsg_min_torque_nm.y[i] = static_cast<float>(spec.torque_scale * interpClamped(t_min, src_w));
    peak_nm = std::max(
        {peak_nm, static_cast<double>(p->bsg_max_torque_nm.y[i]), -static_cast<double>(p->bsg_min_torque_nm.y[i])});
  }
  auto& map = p->bsg_efficiency;
  map.x0 = 0.0f;
  map.dx = static_cast<float>(spec.max_speed_radps / (kNx - 1));
  map.y0 = static_cast<float>(-peak_nm);
  map.dy = static_cast<float>(2.0 * peak_nm / (kNy - 1));
  for (int i = 0; i < kNx; ++i) {
    for (int j = 0; j < kNy; ++j) {
      const double eta = effAt(map.x(i) / spec.speed_scale, map.y(j) / spec.torque_scale);
      const double k = spec.loss_scale;
      map.at(i, j) = static_cast<float>(map.y(j) >= 0.0 ? 1.0 / (1.0 + k * (1.0 / std::max(eta, 0.01) - 1.0))
                                                        : std::max(1.0 - k * (1.0 - eta), 0.0));
    }
  }
}

void fillBattery(const BatterySpec& spec, model::VehicleParams* p, double* max_voltage_v, double* min_voltage_v) {
  const CsvTable cell = CsvTable::read(spec.cell_csv);
  requireColumnRange(cell, "soc", 0.0, 1.0, "a state of charge in [0, 1]");
  requireColumnRange(cell, "ocv_V", 0.5, 5.0, "a cell open-circuit voltage in [0.5, 5] V");
  requireColumnRange(cell, "r_discharge_ohm", 1e-5, 1.0, "a cell resistance in (0, 1] ohm");
  requireColumnRange(cell, "r_charge_ohm", 1e-5, 1.0, "a cell resistance in (0, 1] ohm");
  std::vector<std::pair<double, double>> ocv, rd, rc;
  const auto& temp = cell.column("temperature_C");
  for (std::size_t i = 0; i < cell.rows(); ++i) {
    if (temp[i] != spec.temperature_c) continue;
    const double soc = cell.column("soc")[i];
    ocv.emplace_back(soc, cell.column("ocv_V")[i]);
    rd.emplace_back(soc, cell.column("r_discharge_ohm")[i]);
    rc.emplace_back(soc, cell.column("r_charge_ohm")[i]);
  }
  if (ocv.size() < 2) {
    throw std::runtime_error(spec.cell_csv + ": fewer than two rows at temperature_C = " +
                             std::to_string(spec.temperature_c) + " (the INI's battery.temperature_c)");
  }
  const Curve ocv_c = makeCurve(ocv), rd_c = makeCurve(rd), rc_c = makeCurve(rc);
  for (std::size_t i = 1; i < ocv_c.size(); ++i) {
    if (ocv_c[i].second <= ocv_c[i - 1].second) {
      throw std::runtime_error(spec.cell_csv + ": ocv_V must rise with soc at " + std::to_string(spec.temperature_c) +
                               " degC (it does not at soc = " + std::to_string(ocv_c[i].first) + ")");
    }
  }
  const double ns = spec.n_series, np = spec.n_parallel;
  setAxis(&p->bat_ocv_v, 0.0, 1.0);
  setAxis(&p->bat_r_discharge_ohm, 0.0, 1.0);
  setAxis(&p->bat_r_charge_ohm, 0.0, 1.0);
  for (int i = 0; i < model::kSocPts; ++i) {
    const double soc = p->bat_ocv_v.x(i);
    p->bat_ocv_v.y[i] = static_cast<float>(ns * interpClamped(ocv_c, soc));
    p->bat_r_discharge_ohm.y[i] = static_cast<float>(ns / np * interpClamped(rd_c, soc));
    p->bat_r_charge_ohm.y[i] = static_cast<float>(ns / np * interpClamped(rc_c, soc));
  }

  const CsvTable cap = CsvTable::read(spec.capacity_csv);
  requireColumnRange(cap, "capacity_C_C3", 1.0, 1e7, "a cell capacity in coulombs > 0");
  const auto& ct = cap.column("temperature_C");
  for (std::size_t i = 0; i < cap.rows(); ++i) {
    if (ct[i] != spec.temperature_c) continue;
    p->bat_capacity_as = static_cast<float>(np * cap.column("capacity_C_C3")[i]);
    *max_voltage_v = ns * cap.column("max_voltage_V")[i];
    *min_voltage_v = ns * cap.column("min_voltage_V")[i];
    return;
  }
  throw std::runtime_error(spec.capacity_csv + ": no row at temperature_C = " + std::to_string(spec.temperature_c) +
                           " (the INI's battery.temperature_c)");
}

void fillTorqueConverter(const std::string& tc_csv, model::VehicleParams* p) {
  const CsvTable tc = CsvTable::read(tc_csv);
  requireColumnRange(tc, "speed_ratio", 0.0, 1.0, "a speed ratio in [0, 1]");
  requireColumnRange(tc, "torque_ratio", 0.5, 5.0, "a torque ratio in [0.5, 5]");
  requireColumnRange(tc, "k_factor_radps_per_sqrtNm", 0.1, 1000.0, "a K factor > 0 rad/s/sqrt(N m)");
  const Curve tr = curveOf(tc, "speed_ratio", "torque_ratio");
  const Curve k = curveOf(tc, "speed_ratio", "k_factor_radps_per_sqrtNm");
  if (tr.front().first > 0.0 || tr.back().first < 1.0) {
    throw std::runtime_error(tc_csv + ": speed_ratio must span 0..1");
  }
  setAxis(&p->tc_torque_ratio, 0.0, 1.0);
  setAxis(&p->tc_k_factor, 0.0, 1.0);
  for (int i = 0; i < model::kTcPts; ++i) {
    const double sr = p->tc_torque_ratio.x(i);
    p->tc_torque_ratio.y[i] = static_cast<float>(interpClamped(tr, sr));
    p->tc_k_factor.y[i] = static_cast<float>(interpClamped(k, sr));
  }
}

}  // namespace eco::params
