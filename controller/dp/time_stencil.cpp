// Highway compiles this file once per x86 instruction set (foreach_target.h) and dispatches at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dp/time_stencil.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "dp/time_stencil.hpp"
#include "dp/transition.hpp"

HWY_BEFORE_NAMESPACE();
namespace eco::dp {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;

// lerpFeasible (transition.hpp) on a vector of time nodes with one fraction f: the same selects and the
// same a + f * (b - a).
HWY_INLINE V LerpFeasible(D d, V a, V b, float f) {
  const V lim = hn::Set(d, kFeasibleLimit);
  const V inf = hn::Set(d, kInfeasibleCost);
  const auto fa = a < lim;
  const auto fb = b < lim;
  const V both = hn::Add(a, hn::Mul(hn::Set(d, f), hn::Sub(b, a)));
  const V only_a = f <= 0.5f ? a : inf;
  const V only_b = f >= 0.5f ? b : inf;
  return hn::IfThenElse(fa, hn::IfThenElse(fb, both, only_a), hn::IfThenElse(fb, only_b, inf));
}

// lerpFeasible where both ends are known feasible: its `both` branch.
HWY_INLINE V LerpBoth(V a, V b, V f) { return hn::Add(a, hn::Mul(f, hn::Sub(b, a))); }

// bilerp (transition.hpp) at N consecutive time nodes from the four row pointers (already offset).
HWY_INLINE V Bilerp(D d, const float* p00, const float* p01, const float* p10, const float* p11, float fs,
                    float fv) {
  const V a = LerpFeasible(d, hn::LoadU(d, p00), hn::LoadU(d, p01), fs);
  const V b = LerpFeasible(d, hn::LoadU(d, p10), hn::LoadU(d, p11), fs);
  return LerpFeasible(d, a, b, fv);
}

HWY_INLINE V BilerpAllFeasible(D d, const float* p00, const float* p01, const float* p10, const float* p11, V fs,
                               V fv) {
  const V a = LerpBoth(hn::LoadU(d, p00), hn::LoadU(d, p01), fs);
  const V b = LerpBoth(hn::LoadU(d, p10), hn::LoadU(d, p11), fs);
  return LerpBoth(a, b, fv);
}

// Superset of the time nodes where lerpFeasible(a, b, f) can be feasible, from the ends' feasibility bits.
HWY_INLINE std::uint64_t maybeFeasible(std::uint64_t a, std::uint64_t b, float f) {
  return (a & b) | (f <= 0.5f ? a : 0u) | (f >= 0.5f ? b : 0u);
}

// axisPos (transition.hpp) on a vector of positions: the same operations in the same order.
struct AxisPosV {
  hn::Vec<DI> node;
  V frac;
  hn::Mask<DI> inside;
};
HWY_INLINE AxisPosV axisPosV(D d, V x, float x0, float dx, int n, float snap) {
  const DI di;
  const V s = hn::Div(hn::Sub(x, hn::Set(d, x0)), hn::Set(d, dx));
  const V fl = hn::Floor(s);
  const V f = hn::Sub(s, fl);
  const auto low = f < hn::Set(d, snap);
  const auto high = hn::AndNot(low, f >= hn::Set(d, 1.0f - snap));
  AxisPosV p;
  p.node = hn::Add(hn::ConvertTo(di, fl), hn::IfThenElseZero(hn::RebindMask(di, high), hn::Set(di, 1)));
  p.frac = hn::IfThenZeroElse(hn::Or(low, high), f);
  const auto last = hn::Set(di, n - 1);
  const auto on_node = hn::RebindMask(di, p.frac == hn::Zero(d));
  p.inside = hn::And(p.node > hn::Set(di, -1), hn::Or(p.node < last, hn::And(p.node == last, on_node)));
  return p;
}

// model::socAfter on a vector.
HWY_INLINE V socAfterV(D d, const model::VehicleParams& vp, V soc, V current_a, V dt_s) {
  return hn::Sub(soc, hn::Div(hn::Mul(current_a, dt_s), hn::Set(d, vp.bat_capacity_as)));
}

// socFromCurrent (transition.hpp: model::socAfter, then axisPos on the SoC axis) for a vector of controls;
// the currents are gathered by power slot.
void SocCellsImpl(const model::VehicleParams& vp, const GridSpec& g, float soc, float snap,
                  const float* HWY_RESTRICT cur, const std::int32_t* HWY_RESTRICT cur_ok, const ControlList& list,
                  const SocCells& out) {
  const D d;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < list.n; i += lanes) {
    const auto slot = hn::LoadU(di, list.slot + i);
    const V soc_next = socAfterV(d, vp, hn::Set(d, soc), hn::GatherIndex(d, cur, slot), hn::LoadU(d, list.dt_s + i));
    const AxisPosV p = axisPosV(d, soc_next, g.soc0, g.dsoc, g.n_soc, snap);
    const auto current_ok = hn::GatherIndex(di, cur_ok, slot) != hn::Zero(di);
    hn::StoreU(soc_next, d, out.soc_next + i);
    hn::StoreU(p.node, di, out.isoc + i);
    hn::StoreU(p.frac, d, out.fs + i);
    hn::StoreU(hn::IfThenElseZero(hn::And(p.inside, current_ok), hn::Set(di, 1)), di, out.ok + i);
  }
}

// greenAtTime(windows, arrivalTime(g, l, shift, ft)) for the lanes' time nodes (first + lane = l + shift).
HWY_INLINE hn::Mask<D> GreenOnArrival(D d, const float* windows, float dt_grid_s, int first, float ft) {
  const DI di;
  const auto nodes = hn::Add(hn::Iota(di, 0), hn::Set(di, first));
  const V t = hn::Mul(hn::Set(d, dt_grid_s), hn::Add(hn::ConvertTo(d, nodes), hn::Set(d, ft)));
  auto green = hn::FirstN(d, 0);
  for (int w = 0; w < kMaxGreenWindows; ++w) {
    green = hn::Or(green, hn::And(hn::Set(d, windows[2 * w]) <= t, t < hn::Set(d, windows[2 * w + 1])));
  }
  return green;
}

// One control of the pair, ready for its vectors of time nodes.
struct Stencil {
  const float *p00, *p01, *p10, *p11;  // the four rows of J_{k+1}, offset by the shift
  std::uint64_t f_maybe;               // bit l: F[l] may be feasible
  std::uint64_t corners;               // bit t: all four corners safe at t (rowBits)
  float fs, fv, ft, stage;
  int shift, d1, l_end, control;
};

HWY_INLINE Stencil makeStencil(const float* j_next, const std::uint64_t* row_feasible, int n_t,
                               const ControlList& list, const SocCells& cells, int i, int it_end) {
  Stencil st;
  st.shift = list.shift[i];
  st.d1 = list.d1[i];
  st.l_end = std::min(list.l_end[i], it_end);
  st.fs = cells.fs[i];
  st.fv = list.fv[i];
  st.ft = list.ft[i];
  st.stage = list.stage[i];
  st.control = list.control[i];
  const int is1 = st.fs > 0.0f ? cells.isoc[i] + 1 : cells.isoc[i];  // cellRows' corners, as rows
  const int row00 = list.row_v0[i] + cells.isoc[i], row01 = list.row_v0[i] + is1;
  const int row10 = list.row_v1[i] + cells.isoc[i], row11 = list.row_v1[i] + is1;
  const std::uint64_t m00 = row_feasible[2 * row00], m01 = row_feasible[2 * row01];
  const std::uint64_t m10 = row_feasible[2 * row10], m11 = row_feasible[2 * row11];
  const std::uint64_t b_maybe = maybeFeasible(maybeFeasible(m00, m01, st.fs), maybeFeasible(m10, m11, st.fs), st.fv);
  st.f_maybe = (b_maybe >> st.shift) | (b_maybe >> (st.shift + st.d1));
  st.corners = row_feasible[2 * row00 + 1] & row_feasible[2 * row01 + 1] & row_feasible[2 * row10 + 1] &
               row_feasible[2 * row11 + 1];
  st.p00 = j_next + static_cast<size_t>(row00) * n_t + st.shift;
  st.p01 = j_next + static_cast<size_t>(row01) * n_t + st.shift;
  st.p10 = j_next + static_cast<size_t>(row10) * n_t + st.shift;
  st.p11 = j_next + static_cast<size_t>(row11) * n_t + st.shift;
  return st;
}

// The candidates of one control at the lanes' time nodes l .. l + lanes - 1 (l < l_end) and the argmin
// update of that vector of the running minimum.
HWY_INLINE void relaxVector(D d, const Stencil& st, int l, const float* windows, float dt_grid_s, V* best,
                            hn::Vec<DI>* best_c) {
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const int count = std::min(lanes, st.l_end - l);
  if (((st.f_maybe >> l) & ((std::uint64_t{1} << count) - 1)) == 0) return;  // all kInfeasibleCost
  const std::uint64_t read = (std::uint64_t{1} << (count + st.d1)) - 1;      // nodes l + shift on
  V t;  // tlerp of the two bilinear values
  if (((st.corners >> (l + st.shift)) & read) == read) {  // every lerp is lerpFeasible's `both`
    const V fs = hn::Set(d, st.fs), fv = hn::Set(d, st.fv);
    const V b0 = BilerpAllFeasible(d, st.p00 + l, st.p01 + l, st.p10 + l, st.p11 + l, fs, fv);
    const V b1 =
        st.d1 ? BilerpAllFeasible(d, st.p00 + l + 1, st.p01 + l + 1, st.p10 + l + 1, st.p11 + l + 1, fs, fv) : b0;
    t = LerpBoth(b0, b1, hn::Set(d, st.ft));
  } else {
    const V b0 = Bilerp(d, st.p00 + l, st.p01 + l, st.p10 + l, st.p11 + l, st.fs, st.fv);
    const V b1 = st.d1 ? Bilerp(d, st.p00 + l + 1, st.p01 + l + 1, st.p10 + l + 1, st.p11 + l + 1, st.fs, st.fv) : b0;
    t = LerpFeasible(d, b0, b1, st.ft);
  }
  const V f = hn::Add(hn::Set(d, st.stage), t);
  auto better = hn::And(f < *best, hn::FirstN(d, static_cast<size_t>(count)));
  if (windows) better = hn::And(better, GreenOnArrival(d, windows, dt_grid_s, l + st.shift, st.ft));
  *best = hn::IfThenElse(better, f, *best);
  *best_c = hn::IfThenElse(hn::RebindMask(di, better), hn::Set(di, st.control), *best_c);
}

// kVectors consecutive vectors of time nodes from l0, held in registers over all the controls.
template <int kVectors>
HWY_NOINLINE void relaxBlock(const float* HWY_RESTRICT j_next, const std::uint64_t* HWY_RESTRICT row_feasible,
                             const GridSpec& g, const float* windows, const ControlList& list, const SocCells& cells,
                             int l0, int it_end, float* HWY_RESTRICT best, std::int32_t* HWY_RESTRICT best_c) {
  const D d;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  V bv[kVectors];
  hn::Vec<DI> bc[kVectors];
  for (int j = 0; j < kVectors; ++j) {
    bv[j] = hn::LoadU(d, best + l0 + j * lanes);
    bc[j] = hn::LoadU(di, best_c + l0 + j * lanes);
  }
  for (int i = 0; i < list.n; ++i) {
    if (!cells.ok[i] || list.l_end[i] <= l0 || (windows && list.stops[i])) continue;
    const Stencil st = makeStencil(j_next, row_feasible, g.n_t, list, cells, i, it_end);
#pragma GCC unroll 8  // whole: bv / bc stay in registers
    for (int j = 0; j < kVectors; ++j) {
      const int l = l0 + j * lanes;
      if (l < st.l_end) relaxVector(d, st, l, windows, g.dt_grid_s, &bv[j], &bc[j]);
    }
  }
  for (int j = 0; j < kVectors; ++j) {
    hn::StoreU(bv[j], d, best + l0 + j * lanes);
    hn::StoreU(bc[j], di, best_c + l0 + j * lanes);
  }
}

constexpr int kMaxBlockVectors = 5;

void RelaxStencils(const float* HWY_RESTRICT j_next, const std::uint64_t* HWY_RESTRICT row_feasible,
                   const GridSpec& g, const float* windows, const ControlList& list, const SocCells& cells,
                   int it_lo, int it_end, float* HWY_RESTRICT best, std::int32_t* HWY_RESTRICT best_c) {
  const int lanes = static_cast<int>(hn::Lanes(D()));
  for (int l0 = it_lo; l0 < it_end; l0 += kMaxBlockVectors * lanes) {
    switch (std::min(kMaxBlockVectors, (it_end - l0 + lanes - 1) / lanes)) {
      case 1: relaxBlock<1>(j_next, row_feasible, g, windows, list, cells, l0, it_end, best, best_c); break;
      case 2: relaxBlock<2>(j_next, row_feasible, g, windows, list, cells, l0, it_end, best, best_c); break;
      case 3: relaxBlock<3>(j_next, row_feasible, g, windows, list, cells, l0, it_end, best, best_c); break;
      case 4: relaxBlock<4>(j_next, row_feasible, g, windows, list, cells, l0, it_end, best, best_c); break;
      default: relaxBlock<kMaxBlockVectors>(j_next, row_feasible, g, windows, list, cells, l0, it_end, best, best_c);
    }
  }
}

// lerpFeasible with a fraction per lane.
HWY_INLINE V LerpFeasibleLanes(D d, V a, V b, V f) {
  const V lim = hn::Set(d, kFeasibleLimit);
  const V inf = hn::Set(d, kInfeasibleCost);
  const V half = hn::Set(d, 0.5f);
  const auto fa = a < lim;
  const auto fb = b < lim;
  const V both = hn::Add(a, hn::Mul(f, hn::Sub(b, a)));
  const V only_a = hn::IfThenElse(f <= half, a, inf);
  const V only_b = hn::IfThenElse(f >= half, b, inf);
  return hn::IfThenElse(fa, hn::IfThenElse(fb, both, only_a), hn::IfThenElse(fb, only_b, inf));
}

// bilerp at v = 0 (cellRows(g, 0, 0, isoc, fs): the speed corners coincide) at per-lane SoC cells and time
// nodes, gathered.
HWY_INLINE V BilerpAtRest(D d, const float* j_next, int n_t, hn::Vec<DI> isoc, V fs, hn::Vec<DI> it) {
  const DI di;
  const auto is1 = hn::Add(isoc, hn::IfThenElseZero(hn::RebindMask(di, fs > hn::Zero(d)), hn::Set(di, 1)));
  const auto nt = hn::Set(di, n_t);
  const V a0 = hn::GatherIndex(d, j_next, hn::Add(hn::Mul(isoc, nt), it));
  const V a1 = hn::GatherIndex(d, j_next, hn::Add(hn::Mul(is1, nt), it));
  const V a = LerpFeasibleLanes(d, a0, a1, fs);
  return LerpFeasible(d, a, a, 0.0f);
}

// signalStopCandidate (transition.hpp) for the lanes' time nodes it .. it + lanes - 1 of one stopping control.
HWY_INLINE V SignalStopCandidates(D d, const float* j_next, const model::VehicleParams& vp, const GridSpec& g,
                                  float gamma, float snap, const float* windows, const SignalStop& st, int it) {
  const DI di;
  const V inf = hn::Set(d, kInfeasibleCost);
  const auto nodes = hn::Add(hn::Iota(di, 0), hn::Set(di, it + st.shift));
  const V a_s = hn::Mul(hn::Set(d, g.dt_grid_s), hn::Add(hn::ConvertTo(d, nodes), hn::Set(d, st.ft)));
  // departureTime: a_s in green, else the start of the first window after it (windows ascending).
  auto green = hn::FirstN(d, 0);
  V next_start = hn::Set(d, -1.0f);
  for (int w = kMaxGreenWindows - 1; w >= 0; --w) {
    const V ws = hn::Set(d, windows[2 * w]), we = hn::Set(d, windows[2 * w + 1]);
    green = hn::Or(green, hn::And(ws <= a_s, a_s < we));
    next_start = hn::IfThenElse(hn::And(ws > a_s, ws < we), ws, next_start);
  }
  const V dep_s = hn::IfThenElse(green, a_s, next_start);
  const auto departs = dep_s >= hn::Zero(d);
  const AxisPosV pt = axisPosV(d, dep_s, 0.0f, g.dt_grid_s, g.n_t, snap);
  const V wait_s = hn::Sub(dep_s, a_s);
  const V soc_w = socAfterV(d, vp, hn::Set(d, st.soc_next), hn::Set(d, st.i_aux_a), wait_s);
  const AxisPosV ps = axisPosV(d, soc_w, g.soc0, g.dsoc, g.n_soc, snap);
  const auto ok = hn::And(departs, hn::And(hn::RebindMask(d, pt.inside), hn::RebindMask(d, ps.inside)));
  // Lanes that fail read node 0 (the gathers stay inside J_{k+1}).
  const auto ok_i = hn::RebindMask(di, ok);
  const auto isoc = hn::IfThenElseZero(ok_i, ps.node), t0 = hn::IfThenElseZero(ok_i, pt.node);
  const auto t1 = hn::Add(t0, hn::IfThenElseZero(hn::RebindMask(di, pt.frac > hn::Zero(d)), hn::Set(di, 1)));
  const V j0 = BilerpAtRest(d, j_next, g.n_t, isoc, ps.frac, t0);
  const V j1 = BilerpAtRest(d, j_next, g.n_t, isoc, ps.frac, t1);
  const V wait_cost = hn::Add(hn::Mul(hn::Set(d, 1.0f - gamma), wait_s), hn::Set(d, gamma * vp.eng_restart_fuel_g));
  const V f = hn::Add(hn::Add(hn::Set(d, st.stage), wait_cost), LerpFeasibleLanes(d, j0, j1, pt.frac));
  return hn::IfThenElse(ok, f, inf);
}

void RelaxSignalStops(const float* HWY_RESTRICT j_next, const model::VehicleParams& vp, const GridSpec& g,
                      float gamma, float snap, const float* windows, const SignalStop* stops, int n, int it_lo,
                      int it_end, float* HWY_RESTRICT best, std::int32_t* HWY_RESTRICT best_c) {
  const D d;
  const DI di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < n; ++i) {
    const auto control = hn::Set(di, stops[i].control);
    for (int it = it_lo; it < it_end; it += lanes) {
      const V f = SignalStopCandidates(d, j_next, vp, g, gamma, snap, windows, stops[i], it);
      const V old = hn::LoadU(d, best + it);
      const auto old_c = hn::LoadU(di, best_c + it);
      // (cost, control) order: the same J and mu as one ascending scan with strict <.
      const auto better_i = hn::Or(hn::RebindMask(di, f < old),
                                   hn::And(hn::RebindMask(di, f == old), control < old_c));
      const auto better = hn::And(hn::RebindMask(d, better_i), hn::FirstN(d, static_cast<size_t>(it_end - it)));
      hn::StoreU(hn::IfThenElse(better, f, old), d, best + it);
      hn::StoreU(hn::IfThenElse(hn::RebindMask(di, better), control, old_c), di, best_c + it);
    }
  }
}

// The corridor DP's moving candidates of one (speed, control) over its time axis (relaxTimeRow): whole
// vectors where every read lies before the end, the rest with the scalar expression.
void RelaxTimeRow(const float* HWY_RESTRICT j_next, const CellRows& rows, int shift, float ft, float stage, int end,
                  float* HWY_RESTRICT row) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const int d1 = ft > 0.0f ? 1 : 0;
  const float* p00 = j_next + rows.r00 + shift;
  const float* p01 = j_next + rows.r01 + shift;
  const float* p10 = j_next + rows.r10 + shift;
  const float* p11 = j_next + rows.r11 + shift;
  const V vstage = hn::Set(d, stage);
  int it = 0;
  for (; it + lanes <= end; it += lanes) {
    const V b0 = Bilerp(d, p00 + it, p01 + it, p10 + it, p11 + it, rows.fs, rows.fv);
    const V b1 = d1 ? Bilerp(d, p00 + it + 1, p01 + it + 1, p10 + it + 1, p11 + it + 1, rows.fs, rows.fv) : b0;
    const V f = hn::Add(vstage, LerpFeasible(d, b0, b1, ft));
    const V old = hn::LoadU(d, row + it);
    hn::StoreU(hn::IfThenElse(f < old, f, old), d, row + it);
  }
  for (; it < end; ++it) row[it] = std::min(row[it], stage + interpNext(j_next, rows, it + shift, ft));
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace eco::dp
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace eco::dp {

HWY_EXPORT(SocCellsImpl);
HWY_EXPORT(RelaxStencils);
HWY_EXPORT(RelaxSignalStops);
HWY_EXPORT(RelaxTimeRow);
HWY_EXPORT(TargetName);

void socCells(const model::VehicleParams& vp, const GridSpec& g, float soc, float snap, const float* cur,
              const std::int32_t* cur_ok, const ControlList& list, const SocCells& out) {
  HWY_DYNAMIC_DISPATCH(SocCellsImpl)(vp, g, soc, snap, cur, cur_ok, list, out);
}

void relaxStencils(const float* j_next, const std::uint64_t* row_feasible, const GridSpec& g, const float* windows,
                   const ControlList& list, const SocCells& cells, int it_lo, int it_end, float* best,
                   std::int32_t* best_c) {
  HWY_DYNAMIC_DISPATCH(RelaxStencils)(j_next, row_feasible, g, windows, list, cells, it_lo, it_end, best, best_c);
}

void relaxSignalStops(const float* j_next, const model::VehicleParams& vp, const GridSpec& g, float gamma, float snap,
                      const float* windows, const SignalStop* stops, int n, int it_lo, int it_end, float* best,
                      std::int32_t* best_c) {
  HWY_DYNAMIC_DISPATCH(RelaxSignalStops)(j_next, vp, g, gamma, snap, windows, stops, n, it_lo, it_end, best, best_c);
}

void relaxTimeRow(const float* j_next, const CellRows& rows, int shift, float ft, float stage, int end, float* row) {
  HWY_DYNAMIC_DISPATCH(RelaxTimeRow)(j_next, rows, shift, ft, stage, end, row);
}

const char* stencilTarget() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace eco::dp
#endif
