#include "dp/corridor_dp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dp/route_dp.hpp"
#include "dp/time_stencil.hpp"
#include "dp/transition.hpp"

namespace eco::dp {

namespace {

constexpr double kOpenEnd_s = 1.0e9;
// The terminal's extra where the corridor DP finds no way on (a red ahead that the speed cannot stop for, or
// beyond its time axis), above the largest extra of an end with a way on: large but finite, so that the
// horizon avoids such an end where it can, and is not made infeasible where the car, held back by traffic
// or a grid rounding, cannot (measured: 58 infeasible horizons on urban with light traffic, coarse grid,
// when it was kInfeasibleCost). ~ 5000 s at gamma 0.8.
constexpr float kCorridorInfeasibleCost = 1000.0f;

using WindowList = std::vector<route::GreenWindow>;  // relative to the time origin, sorted [start, end)

// Whether a time is green, and when a car standing at the line from time a may leave (a in green, else the next
// window's start; -1: none), along times that never decrease, each search starting at the window the last one
// found (the windows sorted and disjoint, as relativeWindows makes them). A fresh cursor answers for any one time.
class WindowCursor {
 public:
  explicit WindowCursor(const WindowList& w) : w_(w.data()), n_(static_cast<int>(w.size())) {}
  bool green(double t) {
    i_ = windowEndingAfter(w_, n_, i_, t);
    return windowGreen(w_, n_, i_, t);
  }
  double departure(double a) {
    i_ = windowEndingAfter(w_, n_, i_, a);
    return windowDeparture_s(w_, n_, i_, a);
  }

 private:
  const route::GreenWindow* w_;
  int n_;
  int i_ = 0;
};

// A signal's windows relative to t0, ends moved earlier by the margin, open from known_until on; sorted, and
// overlapping windows merged (the same green times and departures).
WindowList relativeWindows(const CorridorSignal& sig, double t0, float margin_s) {
  WindowList w;
  const double open_from = sig.known_until_s;
  for (const route::GreenWindow& g : sig.green) {
    if (g.start_s >= open_from) break;
    const double end = std::min(g.end_s, open_from);
    // A window running into the unknown part is not cut short by the margin: it stays open.
    const double end_m = end >= open_from ? end : end - margin_s;
    if (end_m <= g.start_s || end_m <= t0) continue;
    const route::GreenWindow rel{std::max(g.start_s, t0) - t0, end_m - t0};
    if (!w.empty() && rel.start_s <= w.back().end_s) {
      w.back().end_s = std::max(w.back().end_s, rel.end_s);
    } else {
      w.push_back(rel);
    }
  }
  const double open_rel = std::max(open_from, t0) - t0;
  if (!w.empty() && w.back().end_s >= open_rel) {
    w.back().end_s = kOpenEnd_s;
  } else {
    w.push_back({open_rel, kOpenEnd_s});
  }
  return w;
}

// The layout of V_open's rows: one value per speed node (a one-node time axis).
GridSpec openGrid(GridSpec g) {
  g.n_t = 1;
  return g;
}

AxisPos clampedPos(float x, float dx, int n) {
  AxisPos p = axisPos(x, 0.0f, dx, n, kSnapFraction);
  if (!p.inside && p.i < 0) p = AxisPos{0, 0.0f, true};
  if (!p.inside) p = AxisPos{n - 1, 0.0f, true};
  return p;
}

}  // namespace

std::vector<CorridorSignal> corridorSignals(const route::SpatForecast& spat) {
  std::vector<CorridorSignal> out;
  for (const route::SignalForecast& s : spat.signals) out.push_back({s.signal_id, s.green, spat.t_now_s + spat.horizon_s});
  return out;
}

CorridorDp::CorridorDp(const route::Route& route, const GridSpec& h, const model::VehicleParams& vp,
                       const DpSettings& settings, const CorridorOptions& opt)
    : route_(route), grid_(h), vp_(vp), settings_(settings), opt_(opt) {
  route.validate();
  if (!(opt.dv_mps > 0.0f) || opt.n_te < 2 || opt.n_tb < 2 || !(opt.span_s > 0.0f) || opt.green_end_margin_s < 0.0f ||
      !(opt.late_cost_per_s >= 0.0f)) {
    throw std::invalid_argument("corridor DP: expected dv_mps > 0, at least 2 nodes of T_eng and T_bsg, span_s > 0, "
                                "green_end_margin_s >= 0 and late_cost_per_s >= 0");
  }
  if (std::fabs(route.dd_m - h.dd_m) > 1e-6f) {
    throw std::invalid_argument("corridor DP: route '" + route.name + "' dd_m " + std::to_string(route.dd_m) +
                                " differs from the grid's " + std::to_string(h.dd_m));
  }
  grid_.n_v = static_cast<int>(std::ceil(h.vMax() / opt.dv_mps)) + 1;
  grid_.dv_mps = h.vMax() / static_cast<float>(grid_.n_v - 1);
  grid_.n_soc = 1;
  grid_.soc0 = opt.soc_nominal;
  grid_.dsoc = 0.0f;
  const float te_max = h.tEng(h.n_te - 1), tb_max = h.tBsg(h.n_tb - 1);
  grid_.n_te = opt.n_te;
  grid_.dt_eng_nm = (te_max - h.t_eng0_nm) / static_cast<float>(opt.n_te - 1);
  grid_.n_tb = opt.n_tb;
  grid_.dt_bsg_nm = (tb_max - h.t_bsg0_nm) / static_cast<float>(opt.n_tb - 1);
  grid_.n_t = 0;
  soc_price_ = socPrice(vp, settings, opt.soc_nominal, opt.soc_correction_efficiency);
  timed_.wait = CorridorWait{settings.gamma, soc_price_, opt.soc_nominal, 0.0f};
  model::batteryCurrent_a(vp, opt.soc_nominal, vp.aux_power_w, &timed_.wait.i_aux_a);

  buildOpenValue();
}

// The timed steps of every station, and V_open: every signal open, no time state (the route DP's reading),
// J = 0 at the route's end.
void CorridorDp::buildOpenValue() {
  const int n_st = route_.stations(), nv = grid_.n_v;
  open_.assign(static_cast<size_t>(n_st) * nv, kInfeasibleCost);
  std::fill_n(open_.begin() + static_cast<std::ptrdiff_t>(n_st - 1) * nv, nv, 0.0f);
  open_time_ = open_;
  const GridSpec g1 = openGrid(grid_);
  std::vector<Step> all, open_signal;
  std::vector<int> open_begin(nv + 1);
  timed_.n_v = nv;
  timed_.begin.assign(static_cast<size_t>(n_st - 1) * (nv + 1), 0);
  timed_.signal.assign(n_st - 1, 0);
  timed_.steps.clear();
  for (int s = n_st - 2; s >= 0; --s) {
    int* timed_begin = timed_.begin.data() + static_cast<size_t>(s) * (nv + 1);
    buildSteps(s, false, &all);
    feasibleSteps(all, timed_begin, &timed_.steps);
    // Open and timed steps differ only where a signal ends the step (a stop line or not).
    const bool signal = route_.feature[s + 1] == route::Feature::kSignal;
    timed_.signal[s] = signal ? 1 : 0;
    if (signal) {
      buildSteps(s, true, &all);
      open_signal.clear();
      feasibleSteps(all, open_begin.data(), &open_signal);
    }
    const int* begin = signal ? open_begin.data() : timed_begin;
    const Step* steps = signal ? open_signal.data() : timed_.steps.data();
    const float* jn = open_.data() + static_cast<size_t>(s + 1) * nv;
    float* jh = open_.data() + static_cast<size_t>(s) * nv;
    const float* tn = open_time_.data() + static_cast<size_t>(s + 1) * nv;
    float* th = open_time_.data() + static_cast<size_t>(s) * nv;
    for (int iv = 0; iv < nv; ++iv) {
      float best = kInfeasibleCost, best_t = kInfeasibleCost;
      for (int i = begin[iv]; i < begin[iv + 1]; ++i) {
        const Step& st = steps[i];
        const CellRows rows = cellRows(g1, st.iv_next, st.fv_next, 0, 0.0f);
        const float f = st.cost + bilerp(jn, rows, 0);
        if (f < best) {
          best = f;
          best_t = st.dt_s + bilerp(tn, rows, 0);
        }
      }
      jh[iv] = best;
      th[iv] = best < kFeasibleLimit ? best_t : kInfeasibleCost;
    }
  }
}

void CorridorDp::feasibleSteps(const std::vector<Step>& all, int* begin, std::vector<Step>* steps) const {
  const int nv = grid_.n_v, nc = grid_.nControls();
  for (int iv = 0; iv < nv; ++iv) {
    begin[iv] = static_cast<int>(steps->size());
    for (int c = 0; c < nc; ++c) {
      const Step& st = all[static_cast<size_t>(iv) * nc + c];
      if (st.feasible) steps->push_back(st);
    }
  }
  begin[nv] = static_cast<int>(steps->size());
}

bool CorridorDp::insideTimeAxis(const Step& st) const { return corridorStepInside(st, grid_.n_t); }

CorridorDp::Step CorridorDp::stepFrom(int s, bool open, float v_mps, int c) const {
  Step out{};
  GridSpec g = grid_;
  g.n_t = 1 << 24;  // no end of the time axis: any step time is inside
  const route::Feature f = route_.feature[s + 1];
  // Between stop lines the car keeps moving (DpSettings::v_min_moving_mps), as in the horizon.
  const float v_min_next_mps = f == route::Feature::kNone
                                   ? std::max(route_.v_min_mps[s + 1], settings_.v_min_moving_mps)
                                   : route_.v_min_mps[s + 1];
  const std::uint8_t end_feature = f == route::Feature::kStopSign
                                       ? kEndStopSign
                                       : (f == route::Feature::kSignal && !open ? kEndSignal : kEndNone);
  const StepLimits lim =
      stepLimitsFor(settings_, route_.grade_rad[s], v_min_next_mps, route_.v_max_mps[s + 1], end_feature);
  const Transition tr = evalTransition(vp_, g, lim, v_mps, grid_.tEng(c / grid_.n_tb), grid_.tBsg(c % grid_.n_tb));
  if (!tr.feasible) return out;
  float i_a = 0.0f;
  if (!socCurrent(vp_, opt_.soc_nominal, tr.bat_power_w, &i_a)) return out;
  const float dsoc = opt_.soc_nominal - model::socAfter(vp_, opt_.soc_nominal, i_a, tr.dt_s);
  return Step{tr.stage_cost + soc_price_ * dsoc, tr.dt_s, tr.v_next_mps, tr.iv_next, tr.fv_next, tr.it_shift, tr.ft_shift, true,
              tr.stops != 0};
}

// The transitions of step s -> s+1 for every (v node, control); nodes faster than the limit at s: none.
void CorridorDp::buildSteps(int s, bool open, std::vector<Step>* out) const {
  const int nv = grid_.n_v, nc = grid_.nControls();
  out->assign(static_cast<size_t>(nv) * nc, Step{});
  const float v_cap = route_.v_max_mps[s] + grid_.dv_mps;
#pragma omp parallel for schedule(static)
  for (int e = 0; e < nv * nc; ++e) {
    if (grid_.v(e / nc) <= v_cap) (*out)[e] = stepFrom(s, open, grid_.v(e / nc), e % nc);
  }
}

void CorridorDp::setRelax(std::unique_ptr<CorridorRelax> relax) {
  first_station_ = -1;  // a table lives where its recursion ran: unsolved until the next solve
  relax_table_ = nullptr;
  if (relax) relax->setSteps(timed_, vp_);
  relax_ = std::move(relax);
}

const float* CorridorDp::table() const {
  if (!solved()) return nullptr;
  return relax_ ? relax_table_ : value_.data();
}

size_t CorridorDp::tableFloats() const {
  if (!solved()) return 0;
  return static_cast<size_t>(route_.stations() - first_station_) * grid_.n_v * grid_.n_t;
}

// The time axis: the earliest arrival at the route's end (every step at the faster of its two limits plus the one
// speed node above a limit that buildSteps keeps) plus the span. Nodes earlier than a station's earliest arrival
// are solved too: leaving them out would make the boundary of the solved set creep up the time axis by up to a
// node per station (lerpFeasible), into the times a car can reach.
void CorridorDp::setTimeAxis(int station) {
  const int last = route_.stations() - 1;
  double earliest_end_s = 0.0;
  for (int s = station + 1; s <= last; ++s) {
    const float v = std::min(grid_.vMax(), std::max(route_.v_max_mps[s - 1], route_.v_max_mps[s]) + grid_.dv_mps);
    earliest_end_s += route_.dd_m / v;
  }
  grid_.n_t = static_cast<int>(std::ceil((earliest_end_s + opt_.span_s) / grid_.dt_grid_s)) + 1;
}

void CorridorDp::gatherWindows(int station, double t_s, const std::vector<CorridorSignal>& signals) {
  const int last = route_.stations() - 1;
  windows_.assign(last - station + 1, {});
  for (int s = last - 1; s >= station; --s) {
    if (route_.feature[s + 1] != route::Feature::kSignal) continue;
    const int id = route_.signal_id[s + 1];
    const auto it =
        std::find_if(signals.begin(), signals.end(), [&](const CorridorSignal& c) { return c.signal_id == id; });
    if (it == signals.end()) {
      throw std::invalid_argument("corridor DP: signal " + std::to_string(id) + " at station " + std::to_string(s + 1) +
                                  " of route '" + route_.name + "' has no windows");
    }
    windows_[s - station] = relativeWindows(*it, t_s, opt_.green_end_margin_s);
  }
}

float tripEndCost(double t_s, double arrival_deadline_s, double reference_arrival_s, float late_cost_per_s,
                  float gamma) {
  const double late_s = std::max(0.0, t_s - arrival_deadline_s);
  const double early_s = std::max(0.0, reference_arrival_s - t_s);
  return late_cost_per_s * static_cast<float>(late_s) + (1.0f - gamma) * static_cast<float>(early_s);
}

void CorridorDp::fillEndValue(double t_s, double arrival_deadline_s, double reference_arrival_s,
                              float* j_end) const {
  const int nt = grid_.n_t, nv = grid_.n_v;
  const float dt = grid_.dt_grid_s;
  for (int it = 0; it < nt; ++it) {
    const float end_cost =
        tripEndCost(t_s + dt * it, arrival_deadline_s, reference_arrival_s, opt_.late_cost_per_s, settings_.gamma);
    for (int iv = 0; iv < nv; ++iv) j_end[static_cast<size_t>(iv) * nt + it] = end_cost;
  }
}

void CorridorDp::solve(int station, double t_s, const std::vector<CorridorSignal>& signals,
                       double arrival_deadline_s, double reference_arrival_s) {
  const int last = route_.stations() - 1;
  if (station < 0 || station >= last) {
    throw std::invalid_argument("corridor DP: station " + std::to_string(station) + " outside 0 .. " +
                                std::to_string(last - 1) + " of route '" + route_.name + "'");
  }
  const auto t_start = std::chrono::steady_clock::now();
  first_station_ = -1;  // solved once the recursion has run
  setTimeAxis(station);
  t_origin_s_ = t_s;
  gatherWindows(station, t_s, signals);
  const int n_st = last - station + 1;
  const size_t per_station = static_cast<size_t>(grid_.n_v) * grid_.n_t;
  if (relax_) {
    j_end_.resize(per_station);
    fillEndValue(t_s, arrival_deadline_s, reference_arrival_s, j_end_.data());
    relax_table_ = relax_->solve(CorridorSolveInput{station, last, grid_, j_end_.data(), &windows_});
  } else {
    value_.resize(per_station * n_st);  // every layer is written: the end here, the others by relaxStation
    fillEndValue(t_s, arrival_deadline_s, reference_arrival_s, value_.data() + per_station * (n_st - 1));
    // One team of threads for the whole recursion: each station's rows are shared out by relaxStation's `omp
    // for`, whose barrier ends the station, instead of a team started per station (750 a solve on urban).
#pragma omp parallel
    for (int s = last - 1; s >= station; --s) {
      const int k = s - station;
      relaxStation(s, windows_[k], value_.data() + per_station * (k + 1), value_.data() + per_station * k);
    }
  }
  first_station_ = station;
  solve_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
}

// J at station s from J at s + 1 (jn), every speed and time node: the time rows of the moving steps, and at a
// signal only the arrivals in green, and the stops at its line with the wait for the next green (the node
// arithmetic of dp/corridor_cell.hpp, the device's too). Called by every thread of a team (the rows are shared
// out, the barrier at the end waits for all), or by one.
void CorridorDp::relaxStation(int s, const WindowList& win, const float* jn, float* jh) const {
  const int nt = grid_.n_t, nv = grid_.n_v;
  const float dt = grid_.dt_grid_s;
  const bool signal = timed_.signal[s] != 0;
  const int* begin = timed_.begin.data() + static_cast<size_t>(s) * (nv + 1);
#pragma omp for schedule(dynamic, 1)
  for (int iv = 0; iv < nv; ++iv) {
    float* row = jh + static_cast<size_t>(iv) * nt;
    std::fill_n(row, nt, kInfeasibleCost);
    for (int i = begin[iv]; i < begin[iv + 1]; ++i) {
      const Step& st = timed_.steps[i];
      if (!insideTimeAxis(st)) continue;
      WindowCursor cursor(win);  // the arrival time grows with it
      if (signal && st.stops) {  // stop at the line, leave at the next green
        for (int it = 0; it < nt; ++it) {
          const float a = corridorArrival_s(dt, it, st);
          row[it] = lowerCost(row[it], corridorStopCandidate(jn, vp_, grid_, timed_.wait, st, a, cursor.departure(a)));
        }
        continue;
      }
      const CellRows rows = cellRows(grid_, st.iv_next, st.fv_next, 0, 0.0f);
      const int end = corridorMoveEnd(st, nt);  // arrival inside the time axis
      if (!signal) {
        relaxTimeRow(jn, rows, st.it_shift, st.ft_shift, st.cost, end, row);
        continue;
      }
      for (int it = 0; it < end; ++it) {
        if (!cursor.green(corridorArrival_s(dt, it, st))) continue;
        row[it] = lowerCost(row[it], corridorMoveCandidate(jn, rows, st, it));
      }
    }
  }
}

float CorridorDp::waitAt(float wait_s) const { return corridorWaitCost(vp_, timed_.wait, wait_s); }

CorridorDp::Move CorridorDp::moveFrom(int s, float v_mps, double t_go_s, int c) const {
  Move m;
  const Step st = stepFrom(s, false, v_mps, c);
  if (!st.feasible || !insideTimeAxis(st)) return m;
  const bool signal = route_.feature[s + 1] == route::Feature::kSignal;
  const WindowList& win = windows_[s - first_station_];
  m.arrival_s = t_go_s + st.dt_s;
  if (signal && st.stops) {
    const double dep = WindowCursor(win).departure(m.arrival_s - t_origin_s_);
    if (dep < 0.0) return m;
    m.wait_s = dep + t_origin_s_ - m.arrival_s;
    m.v_next_mps = 0.0f;
    m.cost = st.cost + waitAt(static_cast<float>(m.wait_s));
  } else {
    if (signal && !WindowCursor(win).green(m.arrival_s - t_origin_s_)) return m;
    m.v_next_mps = st.v_next_mps;
    m.cost = st.cost;
  }
  const Cell next = cellAt(s + 1, m.v_next_mps, m.arrival_s + m.wait_s);
  m.next_value = valueIn(next);
  m.inside = insideFeasibleNodes(next);
  m.cost += m.next_value;
  m.feasible = m.cost < kFeasibleLimit;
  return m;
}

bool CorridorDp::insideFeasibleNodes(const Cell& cell) const {
  if (cell.j == nullptr) return false;
  for (int iv = cell.v.i; iv <= cell.v.i + (cell.v.f > 0.0f ? 1 : 0); ++iv) {
    for (int it = cell.t.i; it <= cell.t.i + (cell.t.f > 0.0f ? 1 : 0); ++it) {
      if (!(cell.j[static_cast<size_t>(iv) * grid_.n_t + it] < kFeasibleLimit)) return false;
    }
  }
  return true;
}

std::vector<CorridorDp::PlanPoint> CorridorDp::plan(int station, float v_mps, double t_s) const {
  std::vector<PlanPoint> out;
  if (!solved() || station < first_station_ || station >= route_.stations()) return out;
  PlanPoint p{station, t_s, v_mps, 0.0f, 0.0};
  out.push_back(p);
  for (int s = station; s + 1 < route_.stations(); ++s) {
    const double t_go = p.t_s + p.wait_s;
    // The cheapest move whose next state lies among feasible nodes only, else the cheapest: the value rounds
    // the feasible set's boundary to the nearest node (lerpFeasible), so a state just outside it can look
    // feasible (a speed 10 m before a stop sign that a_min cannot stop from), and the plan would end there.
    Move best, best_inside;
    for (int c = 0; c < grid_.nControls(); ++c) {
      const Move m = moveFrom(s, p.v_mps, t_go, c);
      if (!m.feasible) continue;
      if (!best.feasible || m.cost < best.cost) best = m;
      if (m.inside && (!best_inside.feasible || m.cost < best_inside.cost)) best_inside = m;
    }
    const Move& next = best_inside.feasible ? best_inside : best;
    if (!next.feasible) break;  // no feasible control: the plan ends here
    p = PlanPoint{s + 1, next.arrival_s, next.v_next_mps, next.wait_s, p.cost + next.cost - next.next_value};
    out.push_back(p);
  }
  return out;
}

CorridorDp::Cell CorridorDp::cellAt(int station, float v_mps, double t_s) const {
  Cell cell{nullptr, clampedPos(v_mps, grid_.dv_mps, grid_.n_v),
            axisPos(static_cast<float>(t_s - t_origin_s_), 0.0f, grid_.dt_grid_s, grid_.n_t, kSnapFraction)};
  if (solved() && station >= first_station_ && station < route_.stations() && cell.t.inside) {
    cell.j = table() + static_cast<size_t>(station - first_station_) * grid_.n_v * grid_.n_t;
  }
  return cell;
}

float CorridorDp::valueIn(const Cell& cell) const {
  if (cell.j == nullptr) return kInfeasibleCost;
  return interpNext(cell.j, cellRows(grid_, cell.v.i, cell.v.f, 0, 0.0f), cell.t.i, cell.t.f);
}

float CorridorDp::value(int station, float v_mps, double t_s) const { return valueIn(cellAt(station, v_mps, t_s)); }

float CorridorDp::openValue(int station, float v_mps) const {
  if (station < 0 || station >= route_.stations()) return kInfeasibleCost;
  const AxisPos pv = clampedPos(v_mps, grid_.dv_mps, grid_.n_v);
  const float* j = open_.data() + static_cast<size_t>(station) * grid_.n_v;
  return bilerp(j, cellRows(openGrid(grid_), pv.i, pv.f, 0, 0.0f), 0);
}

double CorridorDp::openPlanTime_s(int station, float v_mps) const {
  if (station < 0 || station >= route_.stations()) return std::nan("");
  const AxisPos pv = clampedPos(v_mps, grid_.dv_mps, grid_.n_v);
  const float* t = open_time_.data() + static_cast<size_t>(station) * grid_.n_v;
  const float t_s = bilerp(t, cellRows(openGrid(grid_), pv.i, pv.f, 0, 0.0f), 0);
  return t_s < kFeasibleLimit ? t_s : std::nan("");
}

namespace {

// f(extra of the end's (v, t) node, terminal cost) for every state of the horizon's end.
template <class F>
void forEachEnd(const HorizonProblem& h, const std::vector<float>& extra, F f) {
  const GridSpec& hg = h.grid;
  for (int iv = 0; iv < hg.n_v; ++iv) {
    for (int it = 0; it < hg.n_t; ++it) {
      for (int isoc = 0; isoc < hg.n_soc; ++isoc) {
        f(extra[static_cast<size_t>(iv) * hg.n_t + it], h.terminal_cost[hg.stateIndex(iv, isoc, it)]);
      }
    }
  }
}

}  // namespace

void CorridorDp::addToTerminal(HorizonProblem* h) const {
  const int s_end = h->start_station + h->n_steps;
  if (!solved() || s_end < first_station_ || s_end >= route_.stations()) {
    throw std::invalid_argument("corridor DP: terminal station " + std::to_string(s_end) + " is not in the solved range");
  }
  const GridSpec& hg = h->grid;
  // J - V_open per (v, t) node of the horizon's end (kFeasibleLimit where J has no way on, kInfeasibleCost
  // where V_open has none either), and the largest with a way on: an end with no way on must cost more than
  // every end with one, however late (a trip-time budget's lateness grows with the arrival time).
  std::vector<float> extra(static_cast<size_t>(hg.n_v) * hg.n_t);
  float worst_feasible = 0.0f;
  for (int iv = 0; iv < hg.n_v; ++iv) {
    const float v = hg.v(iv);
    const float open = openValue(s_end, v);
    for (int it = 0; it < hg.n_t; ++it) {
      float& e = extra[static_cast<size_t>(iv) * hg.n_t + it];
      if (!(open < kFeasibleLimit)) {
        e = kInfeasibleCost;
        continue;
      }
      const float j = value(s_end, v, h->t_start_s + hg.t(it));
      e = j < kFeasibleLimit ? j - open : kFeasibleLimit;
      if (e < kFeasibleLimit) worst_feasible = std::max(worst_feasible, e);
    }
  }
  // The end's whole terminal (the route value, its SoC price included, plus the extra) with a way on, at its
  // worst: an end with no way on costs at least that plus kCorridorInfeasibleCost, whatever its own route value.
  float worst_total = 0.0f;
  forEachEnd(*h, extra, [&](float e, float c) {
    if (e < kFeasibleLimit && c < kFeasibleLimit) worst_total = std::max(worst_total, c + e);
  });
  const float no_way_on = worst_feasible + kCorridorInfeasibleCost;
  for (int iv = 0; iv < hg.n_v; ++iv) {
    for (int it = 0; it < hg.n_t; ++it) {
      const float e = extra[static_cast<size_t>(iv) * hg.n_t + it];
      for (int isoc = 0; isoc < hg.n_soc; ++isoc) {
        float& c = h->terminal_cost[hg.stateIndex(iv, isoc, it)];
        if (e >= kInfeasibleCost) {
          c = kInfeasibleCost;
        } else if (c < kFeasibleLimit) {
          c = e < kFeasibleLimit ? c + e : std::max(c + no_way_on, worst_total + kCorridorInfeasibleCost);
        }
      }
    }
  }
}

}  // namespace eco::dp
