// cuda: the DP backward recursion on an NVIDIA GPU (paper section IV, "Parallel DP Architecture").
//
// For every problem of the batch:
//   initKernel: J_N = the problem's terminal cost at its own n_steps, J = kInfeasibleCost at every other node.
//   transitionKernel, once for all steps, one thread per (k, v, T_eng, T_bsg): dp::evalTransition, the
//     paper's first kernel (dv, dt, battery power, stage cost, the step's constraints), into one table per
//     step in global memory. Nothing of it depends on J, so it is not launched step by step.
//   relaxKernel, per step k: the problem's blocks share out the (v, xi) pairs of the step's reach box. For
//     each pair the block turns its speed's row of step k's table into records of the candidate controls in
//     shared memory (SoC transition at its xi, the four J_{k+1} rows and the weights; the ~50 % of controls
//     that are pruned leave none), then its threads, as runs of the box's time nodes x control groups, try
//     their group's records at their run's one or two nodes (dp::moveCandidateRun: the second node's time
//     interpolation starts from the value the first ends on): the interpolation weights and the time shift
//     of a control are shared by the whole time axis, and neighbouring threads read neighbouring J_{k+1}
//     entries. The partial minima meet in one 64-bit key per time node (the cost's bits, then the control
//     index) by a shared atomicMin, so the argmin is that of cpu-serial, the lowest index among the minimal
//     costs, whatever the order.
//   forwardKernel, one block per problem: the policy simulated forward from the measured state, as
//     finishPolicy does on the host: per step its threads evaluate the controls at the continuous state
//     (dp::forwardCandidate), the same keys pick the lowest F (ties: the lowest index), and one thread
//     drives the car to the next position (dp::advanceCar). It writes the ForwardSummary (status, first
//     command, violation) that the host turns into the Policy's fields, and copies the J layer the host
//     asked for (tables off).
// Without tables (DpSolver::setKeepTables(false), no host layer) every kernel solves only the nodes the
// measured state can reach (dp/reach.hpp, the boxes computed on the host and packed with the problem), as
// cpu-parallel and cpu-serial do; mu is written only where the host downloads the tables.
// Every value comes from the same ECO_HD functions of dp/transition.hpp and dp/forward_step.hpp that the
// CPU backends call, in the same order, compiled without FMA contraction (-fmad=false; the host uses
// -ffp-contract=off).
//
// Data movement per solve: one host->device copy of the packed problems (pinned staging buffer), all
// kernels as one CUDA graph per batch size (no host round trip between steps), one device->host copy of
// the summaries and, as the caller asked (DpSolver::setKeepTables / setHostLayer), the whole cost-to-go
// and policy tables or one J layer. Device buffers are allocated once per solver and grown only when a
// batch is larger.
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda_check.hpp"
#include "dp/cuda_hook.hpp"
#include "dp/forward_step.hpp"
#include "dp/reach.hpp"
#include "dp/solver_common.hpp"
#include "dp/transition.hpp"

namespace eco::gpu {

namespace {

using dp::AxisPos;
using dp::CellRows;
using dp::GridSpec;
using dp::Transition;

constexpr int kTransitionThreads = 256;
constexpr int kInitThreads = 256;
constexpr int kInitBlocksPerProblem = 64;
// Threads of a relax block: its (v, xi) pair's box time nodes x control groups. One problem leaves most of the
// device idle in the first steps of a horizon (a box of a few pairs), so its blocks get more threads, each
// trying fewer controls; a batch fills the device with blocks.
constexpr int kRelaxThreadsOneProblem = 512;
constexpr int kRelaxThreadsBatch = 256;
// The launch bound: two blocks of 512 threads an SM, at most 64 registers a thread (98 unbounded, which
// keeps one block an SM; 64 spill one word).
constexpr int kRelaxMaxThreads = 512;
constexpr int kRelaxMinBlocks = 2;
constexpr int kMaxRelaxGroups = 256;   // bounds the atomics on one time node's key
constexpr int kRelaxRun = 2;  // time nodes a relax thread takes at most (moveCandidateRun)
constexpr int kNodesPerRunStep = 8;  // a box of 8 k time nodes gives a thread k of them, up to kRelaxRun
constexpr int kForwardThreads = 768;  // one block per problem, a thread per control (690 on the paper grid)
constexpr int kWarp = 32;
constexpr int kMaxBatch = 65535;  // the problem is a grid dimension y or z of the launches

// Per-problem header at the start of its packed block.
struct ProblemHeader {
  int n_steps;
  float gamma;
  float accel_min_mps2;
  float accel_max_mps2;
  float snap_fraction;
  dp::CarState initial;  // where the forward simulation starts
  int host_layer;        // the position whose J the forward kernel copies for the host (-1: none)
  int keep_mu;           // the relax kernel writes mu (the host downloads the tables)
};

// Byte offsets of the arrays inside one packed problem block (sized for the solver's grid.n_steps).
struct PackedLayout {
  size_t v_max, v_min, grade, terminal, end_feature, windows, reach, stride;
};

size_t align16(size_t x) { return (x + 15) & ~static_cast<size_t>(15); }

PackedLayout packedLayout(const GridSpec& g) {
  const size_t s = static_cast<size_t>(g.n_steps);
  PackedLayout l{};
  size_t at = align16(sizeof(ProblemHeader));
  l.v_max = at;
  at = align16(at + (s + 1) * sizeof(float));
  l.v_min = at;
  at = align16(at + (s + 1) * sizeof(float));
  l.grade = at;
  at = align16(at + s * sizeof(float));
  l.terminal = at;
  at = align16(at + static_cast<size_t>(g.nStates()) * sizeof(float));
  l.end_feature = at;
  at = align16(at + s);
  l.windows = at;
  at = align16(at + s * dp::kGreenWindowFloats * sizeof(float));
  l.reach = at;
  at = align16(at + s * sizeof(dp::ReachBox));
  l.stride = at;
  return l;
}

// Views of one problem's packed block on the device.
struct ProblemView {
  const ProblemHeader* header;
  const float* v_max;
  const float* v_min;
  const float* grade;
  const float* terminal;
  const std::uint8_t* end_feature;
  const float* windows;
  const dp::ReachBox* reach;  // per step: the nodes solved
};

__device__ ProblemView viewOf(const unsigned char* packed, const PackedLayout& l, int problem) {
  const unsigned char* b = packed + static_cast<size_t>(problem) * l.stride;
  ProblemView v;
  v.header = reinterpret_cast<const ProblemHeader*>(b);
  v.v_max = reinterpret_cast<const float*>(b + l.v_max);
  v.v_min = reinterpret_cast<const float*>(b + l.v_min);
  v.grade = reinterpret_cast<const float*>(b + l.grade);
  v.terminal = reinterpret_cast<const float*>(b + l.terminal);
  v.end_feature = b + l.end_feature;
  v.windows = reinterpret_cast<const float*>(b + l.windows);
  v.reach = reinterpret_cast<const dp::ReachBox*>(b + l.reach);
  return v;
}

// Green windows of step k's end position, null where it has no signal (HorizonProblem::signalWindows).
__device__ const float* signalWindowsOf(const ProblemView& pv, int k) {
  return pv.end_feature[k] == dp::kEndSignal ? pv.windows + static_cast<size_t>(k) * dp::kGreenWindowFloats : nullptr;
}

// Step k's limits (the same stepLimitsAt as solver_common's stepLimits on the host).
__device__ dp::StepLimits stepLimitsOf(const ProblemView& pv, int k) {
  return dp::stepLimitsAt(pv.grade, pv.v_min, pv.v_max, pv.end_feature, pv.header->gamma, pv.header->accel_min_mps2,
                          pv.header->accel_max_mps2, pv.header->snap_fraction, k);
}

// The forward simulation's result of one problem, as downloaded; begin/end: the device's global timer (ns)
// around the simulation, for the profile.
struct ForwardRecord {
  dp::ForwardSummary summary;
  unsigned long long begin_ns;
  unsigned long long end_ns;
};

// The output buffer of a batch of `capacity` problems, one allocation (and one pinned mirror on the host):
//   [host layers of n_states floats, problem capacity-1 first .. problem 0 last][capacity ForwardRecords]
//   [per problem: J for positions 0..grid.n_steps, then mu for steps 0..grid.n_steps-1]
// so that each of a solve's three downloads is one contiguous range, whatever the batch below capacity:
// records + tables (full tables), the batch's host layers + records (tables off, one layer kept), records
// alone (tables off).
struct OutLayout {
  size_t j_floats;     // (n_steps + 1) * n_states
  size_t mu_shorts;    // n_steps * n_states
  size_t stride;       // table bytes per problem
  size_t layer_bytes;  // one host layer
  size_t records;      // byte offset of the ForwardRecords (the host layers lie just before)
  size_t tables;       // byte offset of the first problem's tables
  size_t bytes;        // the whole buffer
};

OutLayout outLayout(const GridSpec& g, int capacity) {
  OutLayout o{};
  const size_t cap = static_cast<size_t>(capacity);
  o.j_floats = static_cast<size_t>(g.n_steps + 1) * g.nStates();
  o.mu_shorts = static_cast<size_t>(g.n_steps) * g.nStates();
  o.stride = align16(o.j_floats * sizeof(float) + o.mu_shorts * sizeof(std::int16_t));
  o.layer_bytes = align16(static_cast<size_t>(g.nStates()) * sizeof(float));
  o.records = cap * o.layer_bytes;
  o.tables = o.records + align16(cap * sizeof(ForwardRecord));
  o.bytes = o.tables + cap * o.stride;
  return o;
}

__host__ __device__ float* jOf(unsigned char* out, const OutLayout& o, int problem, int k, int n_states) {
  return reinterpret_cast<float*>(out + o.tables + static_cast<size_t>(problem) * o.stride) +
         static_cast<size_t>(k) * n_states;
}

__host__ __device__ std::int16_t* muOf(unsigned char* out, const OutLayout& o, int problem, int k, int n_states) {
  float* j_end = reinterpret_cast<float*>(out + o.tables + static_cast<size_t>(problem) * o.stride) + o.j_floats;
  return reinterpret_cast<std::int16_t*>(j_end) + static_cast<size_t>(k) * n_states;
}

__host__ __device__ ForwardRecord* recordOf(unsigned char* out, const OutLayout& o, int problem) {
  return reinterpret_cast<ForwardRecord*>(out + o.records) + problem;
}

__host__ __device__ float* hostLayerOf(unsigned char* out, const OutLayout& o, int problem) {
  return reinterpret_cast<float*>(out + o.records - (static_cast<size_t>(problem) + 1) * o.layer_bytes);
}

// The transition tables: per problem, per step k = 0 .. grid.n_steps-1, n_v rows of n_controls.
__host__ __device__ size_t stepTableSize(const GridSpec& g) { return static_cast<size_t>(g.n_v) * g.nControls(); }

__device__ size_t stepTableOffset(const GridSpec& g, int problem, int k) {
  return (static_cast<size_t>(problem) * g.n_steps + k) * stepTableSize(g);
}

// The lower of two candidates (F, control): lower F, then lower index. A control is only ever recorded with
// F < kInfeasibleCost, so equal F means both hold a control or neither does: this is the order in which the
// host's ascending strict-< loop keeps its first minimum.
__device__ unsigned long long globalTimerNs() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

// Kernel spans (ECO_CUDA_PROFILE): per launch of the graph, the earliest block start and the latest block end
// of each kernel, as [begins of kSpanSlots][ends of kSpanSlots] in device memory; slot 0 initKernel, 1
// transitionKernel, 2 + k the relax step k, 2 + n_steps the forward kernel. spans == nullptr: not measured.
constexpr int kSpanInit = 0;
constexpr int kSpanTransition = 1;
constexpr int kSpanRelax0 = 2;
__host__ __device__ int spanSlots(const GridSpec& g) { return kSpanRelax0 + g.n_steps + 1; }

__device__ void spanBegin(unsigned long long* spans, int slot) {
  if (spans != nullptr && threadIdx.x == 0) atomicMin(&spans[slot], globalTimerNs());
}

// Called by every thread of the block (a barrier first, so that thread 0's clock reads the block's end).
__device__ void spanEnd(unsigned long long* spans, int slots, int slot) {
  if (spans == nullptr) return;
  __syncthreads();
  if (threadIdx.x == 0) atomicMax(&spans[slots + slot], globalTimerNs());
}

__device__ bool lowerCandidate(float f, int c, float best_f, int best_c) {
  return f < best_f || (f == best_f && c < best_c);
}

// J_N of each problem at its own n_steps (solver_common's initTerminal), and J = kInfeasibleCost at every
// node of positions 0 .. n_steps-1, which the relax kernel then overwrites inside the reach boxes.
__global__ void initKernel(GridSpec g, PackedLayout pl, OutLayout ol, const unsigned char* __restrict__ packed,
                           unsigned char* __restrict__ out, unsigned long long* spans) {
  spanBegin(spans, kSpanInit);
  const int problem = blockIdx.y;
  const int ns = g.nStates();
  const ProblemView pv = viewOf(packed, pl, problem);
  const int n = pv.header->n_steps;
  float* j = jOf(out, ol, problem, 0, ns);
  const int n_nodes = (n + 1) * ns;
  for (int s = blockIdx.x * blockDim.x + threadIdx.x; s < n_nodes; s += gridDim.x * blockDim.x) {
    j[s] = s >= n * ns ? pv.terminal[s - n * ns] : dp::kInfeasibleCost;
  }
  spanEnd(spans, spanSlots(g), kSpanInit);
}

// Kernel 1 of every step in one launch (blockIdx.y = step k): the transition table over (v, T_eng, T_bsg)
// does not depend on J, so the recursion need not wait for it step by step (20 launches fewer).
__global__ void transitionKernel(const model::VehicleParams* __restrict__ vp, GridSpec g, PackedLayout pl,
                                 const unsigned char* __restrict__ packed, Transition* __restrict__ tables,
                                 unsigned long long* spans) {
  spanBegin(spans, kSpanTransition);
  const int k = blockIdx.y;
  const int problem = blockIdx.z;
  const int nc = g.nControls();
  const int e = blockIdx.x * blockDim.x + threadIdx.x;
  const ProblemView pv = viewOf(packed, pl, problem);
  const int iv = e / nc, c = e % nc;
  // no block of step k reads a row outside its box
  if (e < g.n_v * nc && k < pv.header->n_steps && pv.reach[k].hasSpeed(iv)) {
    const dp::StepLimits lim = stepLimitsOf(pv, k);
    tables[stepTableOffset(g, problem, k) + e] =
        dp::evalTransition(*vp, g, lim, g.v(iv), g.tEng(c / g.n_tb), g.tBsg(c % g.n_tb));
  }
  spanEnd(spans, spanSlots(g), kSpanTransition);
}

// A candidate (F, control) as one 64-bit key whose unsigned order is the recursion's: lower F, then lower
// control index, the lowest index among the minimal costs that cpu-serial's ascending strict-< loop keeps.
// The high word is F's bits made monotonic (negative floats flipped whole, positive ones with the sign bit
// set; -0 counts as +0, as the float comparison has it), so that one atomicMin merges partial minima in any
// order with the same result. kNoCandidate: none recorded.
constexpr unsigned long long kNoCandidate = ~0ull;

__device__ unsigned long long candidateKey(float f, int c) {
  unsigned u = __float_as_uint(f == 0.0f ? 0.0f : f);
  u = (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
  return (static_cast<unsigned long long>(u) << 32) | static_cast<unsigned>(c);
}

__device__ float keyCost(unsigned long long key) {
  if (key == kNoCandidate) return dp::kInfeasibleCost;
  const unsigned u = static_cast<unsigned>(key >> 32);
  return __uint_as_float((u & 0x80000000u) != 0u ? (u & 0x7fffffffu) : ~u);
}

__device__ int keyControl(unsigned long long key) {
  return key == kNoCandidate ? dp::kNoControl : static_cast<int>(static_cast<unsigned>(key));
}

// What a relax block keeps of each candidate control of its (v, xi) pair in shared memory.
struct ControlRecord {
  CellRows rows;      // J_{k+1} rows and (v, xi) weights of the next state
  float stage_cost;
  float ft_shift;
  float soc_next;
  float i_aux_a;  // auxiliary-load current after a stop at a signal (auxCurrent at soc_next)
  std::int16_t it_shift;
  std::int16_t control;
  std::uint8_t stops;
};

// Phase A of kernel 2: the records of the candidate controls of this speed row at this SoC, packed at the
// front of rec (*count of them) in no fixed order: the merge by candidateKey does not depend on it. Each
// warp reserves its lanes' slots with one shared atomic.
__device__ void controlRecords(const model::VehicleParams& vp, const GridSpec& g, const dp::StepLimits& lim,
                               const Transition* row, float soc, bool signal, ControlRecord* rec, int* count) {
  const int lane = threadIdx.x % kWarp;
  for (int c0 = threadIdx.x - lane; c0 < g.nControls(); c0 += blockDim.x) {
    const int c = c0 + lane;
    ControlRecord r;
    bool feasible = false;
    if (c < g.nControls()) {
      const Transition tr = row[c];
      AxisPos ps;
      r.i_aux_a = 0.0f;
      feasible = tr.feasible && dp::socTransition(vp, g, soc, tr.bat_power_w, tr.dt_s, lim.snap, &r.soc_next, &ps) &&
                 !(signal && tr.stops && !dp::auxCurrent(vp, r.soc_next, &r.i_aux_a));
      if (feasible) {
        r.rows = dp::cellRows(g, tr.iv_next, tr.fv_next, ps.i, ps.f);
        r.stage_cost = tr.stage_cost;
        r.ft_shift = tr.ft_shift;
        r.it_shift = static_cast<std::int16_t>(tr.it_shift);
        r.control = static_cast<std::int16_t>(c);
        r.stops = static_cast<std::uint8_t>(tr.stops);
      }
    }
    const unsigned mask = __ballot_sync(0xffffffffu, feasible);
    int base = 0;
    if (lane == 0 && mask != 0u) base = atomicAdd(count, __popc(mask));
    base = __shfl_sync(0xffffffffu, base, 0);
    if (feasible) rec[base + __popc(mask & ((1u << lane) - 1u))] = r;
  }
}

// Phase B for one (group, run of n <= kMaxMoveRun time nodes from it): per node the lowest candidateKey over
// the records group, group + groups, ...; windows != nullptr: a signal at this step.
__device__ void bestOfRecords(const float* j_next, const model::VehicleParams& vp, const GridSpec& g,
                              const dp::StepLimits& lim, const float* windows, const ControlRecord* rec, int n_rec,
                              int group, int groups, int it, int n, unsigned long long* key) {
  float best[kRelaxRun];
  int best_c[kRelaxRun];
#pragma unroll
  for (int q = 0; q < kRelaxRun; ++q) {
    best[q] = dp::kInfeasibleCost;
    best_c[q] = dp::kNoControl;
  }
  for (int i = group; i < n_rec; i += groups) {
    const ControlRecord& r = rec[i];
    Transition tr;
    tr.stage_cost = r.stage_cost;
    tr.it_shift = r.it_shift;
    tr.ft_shift = r.ft_shift;
    float f[kRelaxRun];
    if (windows != nullptr && r.stops) {
#pragma unroll
      for (int q = 0; q < kRelaxRun; ++q) {
        f[q] = q < n ? dp::signalStopCandidate(j_next, vp, g, lim, windows, tr, r.soc_next, r.i_aux_a, it + q)
                     : dp::kInfeasibleCost;
      }
    } else {
      dp::moveCandidateRun(j_next, g, tr, r.rows, it, n, windows, f);
    }
#pragma unroll
    for (int q = 0; q < kRelaxRun; ++q) {
      if (q < n && lowerCandidate(f[q], r.control, best[q], best_c[q])) {
        best[q] = f[q];
        best_c[q] = r.control;
      }
    }
  }
#pragma unroll
  for (int q = 0; q < kRelaxRun; ++q) {
    key[q] = best_c[q] == dp::kNoControl ? kNoCandidate : candidateKey(best[q], best_c[q]);
  }
}

// The shared memory of a relax block: one merged key per time node, the records, the step's green windows
// and the record count.
struct RelaxShared {
  unsigned long long* best;
  ControlRecord* rec;
  float* windows;
  int* count;
};

__device__ RelaxShared relaxShared(unsigned char* smem, const GridSpec& g) {
  RelaxShared s;
  s.best = reinterpret_cast<unsigned long long*>(smem);
  s.rec = reinterpret_cast<ControlRecord*>(s.best + g.n_t);
  s.windows = reinterpret_cast<float*>(s.rec + g.nControls());
  s.count = reinterpret_cast<int*>(s.windows + dp::kGreenWindowFloats);
  return s;
}

// J_k (and mu_k where the problem keeps it) of one (v, xi) pair over the box's time nodes it_lo .. it_lo +
// n_box - 1, by the whole block: records, then runs of `run` nodes x groups control groups try them, merged
// per node by a shared atomicMin of their keys. It starts with a barrier: the block's previous pair (or the windows'
// copy) is done with sh before it is reused.
__device__ void relaxPair(const model::VehicleParams& vp, const GridSpec& g, const dp::StepLimits& lim,
                          const float* windows, const Transition* row, const float* j_next, float* j,
                          std::int16_t* mu, int iv, int isoc, int it_lo, int n_box, int run, int groups,
                          const RelaxShared& sh) {
  __syncthreads();
  for (int slot = threadIdx.x; slot < n_box; slot += blockDim.x) sh.best[slot] = kNoCandidate;
  if (threadIdx.x == 0) *sh.count = 0;
  __syncthreads();
  controlRecords(vp, g, lim, row, g.soc(isoc), windows != nullptr, sh.rec, sh.count);
  __syncthreads();
  const int n_rec = *sh.count;
  const int n_runs = (n_box + run - 1) / run;
  for (int item = threadIdx.x; item < n_runs * groups; item += blockDim.x) {
    const int first = (item % n_runs) * run, group = item / n_runs;
    const int n = min(run, n_box - first);
    unsigned long long key[kRelaxRun];
    bestOfRecords(j_next, vp, g, lim, windows, sh.rec, n_rec, group, groups, it_lo + first, n, key);
#pragma unroll
    for (int q = 0; q < kRelaxRun; ++q) {
      if (q < n && key[q] != kNoCandidate) atomicMin(&sh.best[first + q], key[q]);
    }
  }
  __syncthreads();
  for (int slot = threadIdx.x; slot < n_box; slot += blockDim.x) {
    const int s = g.stateIndex(iv, isoc, it_lo + slot);
    j[s] = keyCost(sh.best[slot]);
    if (mu != nullptr) mu[s] = static_cast<std::int16_t>(keyControl(sh.best[slot]));
  }
}

// Kernel 2, step k: the blocks of a problem (blockIdx.y) share out the (v, xi) pairs of its reach box
// (blockIdx.x, blockIdx.x + gridDim.x, ...), so a step's launch costs what its box holds, not the grid.
// The nodes outside the box keep what initKernel wrote (kInfeasibleCost; mu is kept only with the whole grid
// as box). A narrow box (the first steps of a horizon, a time node or two) gets more control groups, each
// trying fewer controls.
__global__ void __launch_bounds__(kRelaxMaxThreads, kRelaxMinBlocks)
    relaxKernel(const model::VehicleParams* __restrict__ vp, GridSpec g, PackedLayout pl, OutLayout ol, int k,
                const unsigned char* __restrict__ packed, const Transition* __restrict__ tables,
                unsigned char* __restrict__ out, unsigned long long* spans) {
  extern __shared__ __align__(16) unsigned char smem[];
  const int problem = blockIdx.y;
  const ProblemView pv = viewOf(packed, pl, problem);
  if (k >= pv.header->n_steps) return;
  const dp::ReachBox box = pv.reach[k];
  const int it_lo = max(box.it_lo, 0), n_box = max(0, min(box.it_hi, g.n_t - 1) - it_lo + 1);
  const int iv_lo = max(box.iv_lo, 0), n_vbox = max(0, min(box.iv_hi, g.n_v - 1) - iv_lo + 1);
  const int is_lo = max(box.is_lo, 0), n_sbox = max(0, min(box.is_hi, g.n_soc - 1) - is_lo + 1);
  const int n_pairs = n_box == 0 ? 0 : n_vbox * n_sbox;
  if (static_cast<int>(blockIdx.x) >= n_pairs) return;
  spanBegin(spans, kSpanRelax0 + k);
  const RelaxShared sh = relaxShared(smem, g);
  const float* windows = signalWindowsOf(pv, k);  // read from shared memory: every candidate tests them
  if (windows != nullptr) {
    for (int i = threadIdx.x; i < dp::kGreenWindowFloats; i += blockDim.x) sh.windows[i] = windows[i];
    windows = sh.windows;  // relaxPair's first barrier orders the copy before any read
  }
  const dp::StepLimits lim = stepLimitsOf(pv, k);
  const int ns = g.nStates();
  const float* j_next = jOf(out, ol, problem, k + 1, ns);
  float* j = jOf(out, ol, problem, k, ns);
  std::int16_t* mu = pv.header->keep_mu ? muOf(out, ol, problem, k, ns) : nullptr;
  // A wide box gives each thread a run of nodes (their interpolations share reads, moveCandidateRun); a
  // narrow one (the first steps of a horizon, a node or two) gives each node more groups of fewer controls.
  const int run = min(kRelaxRun, max(1, n_box / kNodesPerRunStep));
  const int groups = max(1, min(kMaxRelaxGroups, static_cast<int>(blockDim.x) / ((n_box + run - 1) / run)));
  for (int pair = blockIdx.x; pair < n_pairs; pair += gridDim.x) {
    const int iv = iv_lo + pair / n_sbox, isoc = is_lo + pair % n_sbox;
    const Transition* row = tables + stepTableOffset(g, problem, k) + static_cast<size_t>(iv) * g.nControls();
    relaxPair(*vp, g, lim, windows, row, j_next, j, mu, iv, isoc, it_lo, n_box, run, groups, sh);
  }
  spanEnd(spans, spanSlots(g), kSpanRelax0 + k);
}

// The lowest candidateKey of the block's threads, in every thread (every thread calls it); *slot (shared)
// holds kNoCandidate on entry and the result after it.
__device__ unsigned long long blockMinKey(unsigned long long key, unsigned long long* slot) {
  for (int off = kWarp / 2; off > 0; off /= 2) key = min(key, __shfl_down_sync(0xffffffffu, key, off));
  if (threadIdx.x % kWarp == 0 && key != kNoCandidate) atomicMin(slot, key);
  __syncthreads();
  return *slot;
}

// The forward simulation of finishPolicy (solver_common.cpp: forwardSummary) for one problem per block,
// from its measured state over its own n_steps, on the J tables the recursion left in `out`; first the
// copy of the J layer the host asked for (tables off), which needs nothing of the simulation. Step k merges
// into best_key[k % 2]; thread 0 resets the other, which every thread last read before the previous step's
// closing barrier. The thread that evaluated the winner drives on from its model step (advanceCar's own first
// half), so the step's chain holds one model evaluation; thread 0 reports when there is no candidate.
// blockDim.x: a whole number of warps, at most kForwardThreads.
__global__ void __launch_bounds__(kForwardThreads)
    forwardKernel(const model::VehicleParams* __restrict__ vp, GridSpec g, PackedLayout pl, OutLayout ol,
                  const unsigned char* __restrict__ packed, unsigned char* __restrict__ out,
                  unsigned long long* spans) {
  spanBegin(spans, kSpanRelax0 + g.n_steps);
  __shared__ unsigned long long best_key[2];
  __shared__ dp::CarState car;
  __shared__ dp::ForwardSummary summary;
  __shared__ int done;
  __shared__ unsigned long long begin_ns;
  const int problem = blockIdx.x;
  const ProblemView pv = viewOf(packed, pl, problem);
  const int n = pv.header->n_steps, nc = g.nControls(), ns = g.nStates();
  if (pv.header->host_layer >= 0) {
    const float* j = jOf(out, ol, problem, pv.header->host_layer, ns);
    float* layer = hostLayerOf(out, ol, problem);
    for (int s = threadIdx.x; s < ns; s += blockDim.x) layer[s] = j[s];
  }
  if (threadIdx.x == 0) {
    begin_ns = globalTimerNs();
    car = pv.header->initial;
    summary = dp::ForwardSummary{dp::SolveStatus::kInitialOutOfGrid, dp::ForwardViolation::kNone, -1, dp::kNoControl,
                                 dp::kInfeasibleCost};
    done = dp::initialInGrid(g, car) ? 0 : 1;
    best_key[0] = best_key[1] = kNoCandidate;
  }
  __syncthreads();
  for (int k = 0; k < n && !done; ++k) {
    const dp::StepLimits lim = stepLimitsOf(pv, k);
    const float* windows = signalWindowsOf(pv, k);
    const float* j_next = jOf(out, ol, problem, k + 1, ns);
    const dp::CarState x = car;  // read by all before blockMinKey's barrier; the winner's thread writes it after
    float f_min = dp::kInfeasibleCost;
    int c_min = dp::kNoControl;
    dp::ModelStep m_min;
    for (int c = threadIdx.x; c < nc; c += blockDim.x) {
      dp::ModelStep m;
      const float f = dp::forwardCandidate(*vp, g, lim, windows, j_next, x, c, &m);
      if (f < f_min) {
        f_min = f;
        c_min = c;
        m_min = m;
      }
    }
    const unsigned long long key =
        blockMinKey(c_min == dp::kNoControl ? kNoCandidate : candidateKey(f_min, c_min), &best_key[k % 2]);
    const int best_c = keyControl(key);
    if (threadIdx.x == 0) best_key[(k + 1) % 2] = kNoCandidate;
    if (best_c == dp::kNoControl ? threadIdx.x == 0 : c_min == best_c) {
      if (k == 0) {
        summary.first_control = best_c;
        summary.first_cost = keyCost(key);
      }
      dp::ForwardViolation v = dp::ForwardViolation::kNoFeasibleControl;
      if (best_c != dp::kNoControl) {
        const dp::CarStep st = dp::advanceFrom(*vp, g, lim, windows, x, 0.0f, m_min);  // fuel is not reported
        v = st.violation;
        car = st.next;
      }
      if (v != dp::ForwardViolation::kNone) {
        summary.violation = v;
        summary.violation_step = static_cast<std::int16_t>(k);
        done = 1;
      }
    }
    __syncthreads();
  }
  if (threadIdx.x == 0) {
    if (dp::initialInGrid(g, pv.header->initial)) {
      summary.status =
          summary.violation == dp::ForwardViolation::kNone ? dp::SolveStatus::kOk : dp::SolveStatus::kInfeasible;
    }
    ForwardRecord* r = recordOf(out, ol, problem);
    r->summary = summary;
    r->begin_ns = begin_ns;
    r->end_ns = globalTimerNs();
  }
  spanEnd(spans, spanSlots(g), kSpanRelax0 + g.n_steps);
}

// Pinned host memory, freed with cudaFreeHost.
struct PinnedDeleter {
  void operator()(unsigned char* p) const { cudaFreeHost(p); }
};
using PinnedBuffer = std::unique_ptr<unsigned char, PinnedDeleter>;

struct DeviceDeleter {
  void operator()(void* p) const { cudaFree(p); }
};
template <typename T>
using DeviceBuffer = std::unique_ptr<T, DeviceDeleter>;

template <typename T>
DeviceBuffer<T> deviceAlloc(size_t bytes) {
  void* p = nullptr;
  ECO_CUDA_CHECK(cudaMalloc(&p, bytes));
  return DeviceBuffer<T>(static_cast<T*>(p));
}

PinnedBuffer pinnedAlloc(size_t bytes) {
  void* p = nullptr;
  ECO_CUDA_CHECK(cudaMallocHost(&p, bytes));
  return PinnedBuffer(static_cast<unsigned char*>(p));
}

// Copies the downloaded policy (4.4 MB on the paper grid) out of the pinned buffer on all cores: one core's
// memcpy would take longer than the transfer from the device.
void parallelCopy(void* dst, const void* src, size_t bytes) {
  constexpr size_t kChunk = 256 * 1024;
  const long chunks = static_cast<long>((bytes + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (long c = 0; c < chunks; ++c) {
    const size_t at = static_cast<size_t>(c) * kChunk;
    std::memcpy(static_cast<char*>(dst) + at, static_cast<const char*>(src) + at, std::min(kChunk, bytes - at));
  }
}

class CudaDpSolver final : public dp::DpSolver {
 public:
  CudaDpSolver(const GridSpec& grid, const model::VehicleParams& vp)
      : grid_(grid), vp_(vp), packed_layout_(packedLayout(grid)), out_layout_(outLayout(grid, 0)) {
    std::string why;
    if (!cudaDeviceAvailable(&why)) throw std::runtime_error("backend cuda: " + why);
    if (grid.nControls() > 32767) {
      throw std::invalid_argument("backend cuda: grid " + dp::describe(grid) + " has more than 32767 controls");
    }
    smem_bytes_ = relaxSmemBytes();
    int device = 0;
    ECO_CUDA_CHECK(cudaGetDevice(&device));
    int smem_optin = 0;
    ECO_CUDA_CHECK(cudaDeviceGetAttribute(&smem_optin, cudaDevAttrMaxSharedMemoryPerBlockOptin, device));
    if (smem_bytes_ > static_cast<size_t>(smem_optin)) {
      throw std::invalid_argument("backend cuda: grid " + dp::describe(grid) + " needs " +
                                  std::to_string(smem_bytes_) + " B of shared memory per block, the device has " +
                                  std::to_string(smem_optin));
    }
    ECO_CUDA_CHECK(cudaFuncSetAttribute(relaxKernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                        static_cast<int>(smem_bytes_)));
    resident_one_ = residentRelaxBlocks(device, kRelaxThreadsOneProblem);
    ECO_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
    ECO_CUDA_CHECK(cudaEventCreate(&start_));
    ECO_CUDA_CHECK(cudaEventCreate(&stop_));
    if (profiling_) spans_dev_ = deviceAlloc<unsigned long long>(2 * spanSlots(grid_) * sizeof(unsigned long long));
    vp_dev_ = deviceAlloc<model::VehicleParams>(sizeof(model::VehicleParams));
    ECO_CUDA_CHECK(cudaMemcpy(vp_dev_.get(), &vp_, sizeof(model::VehicleParams), cudaMemcpyHostToDevice));
    reserve(1);
  }

  ~CudaDpSolver() override {
    if (profiling_) {
      for (const auto& [batch, profile] : profiles_) profile.print(grid_, batch);
    }
    for (auto& [key, exec] : graphs_) cudaGraphExecDestroy(exec);
    if (start_) cudaEventDestroy(start_);
    if (stop_) cudaEventDestroy(stop_);
    if (stream_) cudaStreamDestroy(stream_);
  }

  dp::Backend backend() const override { return dp::Backend::kCuda; }

  void solveInto(const dp::HorizonProblem& p, dp::Policy* out) override {
    dp::checkProblem(grid_, p);
    solvePacked(&p, 1, out);
  }

  void solveBatch(const std::vector<dp::HorizonProblem>& problems, std::vector<dp::Policy>* out) override {
    out->resize(problems.size());
    if (problems.empty()) return;
    if (problems.size() > static_cast<size_t>(kMaxBatch)) {
      throw std::invalid_argument("backend cuda: a batch of " + std::to_string(problems.size()) +
                                  " problems; at most " + std::to_string(kMaxBatch) + " per call");
    }
    for (const auto& p : problems) dp::checkProblem(grid_, p);
    solvePacked(problems.data(), static_cast<int>(problems.size()), out->data());
  }

 private:
  void reserve(int batch) {
    if (batch <= capacity_) return;
    out_layout_ = outLayout(grid_, batch);
    packed_dev_ = deviceAlloc<unsigned char>(packed_layout_.stride * batch);
    out_dev_ = deviceAlloc<unsigned char>(out_layout_.bytes);
    table_dev_ = deviceAlloc<Transition>(sizeof(Transition) * stepTableSize(grid_) * grid_.n_steps * batch);
    packed_host_ = pinnedAlloc(packed_layout_.stride * batch);
    out_host_ = pinnedAlloc(out_layout_.bytes);
    for (auto& [key, exec] : graphs_) cudaGraphExecDestroy(exec);
    graphs_.clear();  // they captured the old buffers
    capacity_ = batch;
  }

  // The J layer of problem p that the host receives: none with full tables (it gets them all), else the
  // requested position, the problem's last one when its horizon is shorter.
  int hostLayerFor(const dp::HorizonProblem& p) const {
    return keepTables() || hostLayer() < 0 ? -1 : std::min(hostLayer(), p.n_steps);
  }

  void pack(const dp::HorizonProblem& p, unsigned char* block) {
    std::memset(block, 0, packed_layout_.stride);
    ProblemHeader h{p.n_steps,       p.gamma,   p.accel_min_mps2, p.accel_max_mps2,
                    p.snap_fraction, p.initial, hostLayerFor(p), keepTables() ? 1 : 0};
    std::memcpy(block, &h, sizeof h);
    std::memcpy(block + packed_layout_.v_max, p.v_max_mps.data(), p.v_max_mps.size() * sizeof(float));
    std::memcpy(block + packed_layout_.v_min, p.v_min_mps.data(), p.v_min_mps.size() * sizeof(float));
    std::memcpy(block + packed_layout_.grade, p.grade_rad.data(), p.grade_rad.size() * sizeof(float));
    std::memcpy(block + packed_layout_.terminal, p.terminal_cost.data(), p.terminal_cost.size() * sizeof(float));
    std::memcpy(block + packed_layout_.end_feature, p.end_feature.data(), p.end_feature.size());
    std::memcpy(block + packed_layout_.windows, p.green_windows.data(), p.green_windows.size() * sizeof(float));
    dp::reachBoxes(p, vp_, reachableOnly(), &boxes_);
    std::memcpy(block + packed_layout_.reach, boxes_.data(), boxes_.size() * sizeof(dp::ReachBox));
  }

  // The backward recursion of `batch` problems and their forward simulations, as launches on stream_
  // (captured into a graph by graphFor). Always grid.n_steps steps: the kernels of a step beyond a problem's
  // own n_steps return at once, and one graph per batch size serves every mix of horizons, so that a
  // shorter horizon near the route's end never costs a graph capture and instantiation in the middle of a
  // run (a spike of about a millisecond).
  void enqueueSteps(int batch) {
    const GridSpec g = grid_;
    unsigned long long* spans = spans_dev_.get();
    if (spans != nullptr) {  // begins at the largest value (atomicMin), ends at 0 (atomicMax)
      const size_t bytes = spanSlots(g) * sizeof(unsigned long long);
      ECO_CUDA_CHECK(cudaMemsetAsync(spans, 0xff, bytes, stream_));
      ECO_CUDA_CHECK(cudaMemsetAsync(spans + spanSlots(g), 0, bytes, stream_));
    }
    initKernel<<<dim3(kInitBlocksPerProblem, batch), kInitThreads, 0, stream_>>>(g, packed_layout_, out_layout_,
                                                                                packed_dev_.get(), out_dev_.get(), spans);
    ECO_CUDA_CHECK_LAUNCH();
    const dim3 tr_grid((g.n_v * g.nControls() + kTransitionThreads - 1) / kTransitionThreads, g.n_steps, batch);
    transitionKernel<<<tr_grid, kTransitionThreads, 0, stream_>>>(vp_dev_.get(), g, packed_layout_, packed_dev_.get(),
                                                                  table_dev_.get(), spans);
    ECO_CUDA_CHECK_LAUNCH();
    // The blocks of a problem: one problem's, as many as stay resident, at most one per pair; a batch's, one
    // per pair, so that the device is full whatever the boxes (at K = 64 a fixed share of the resident
    // blocks left most of them idle: 1315 solves/s against 2649 with a block per pair, H200).
    const bool one = batch == 1;
    const int relax_threads = one ? kRelaxThreadsOneProblem : kRelaxThreadsBatch;
    const dim3 relax_grid(one ? std::min(resident_one_, g.nVSoc()) : g.nVSoc(), batch);
    for (int k = g.n_steps - 1; k >= 0; --k) {
      relaxKernel<<<relax_grid, relax_threads, smem_bytes_, stream_>>>(vp_dev_.get(), g, packed_layout_, out_layout_, k,
                                                                       packed_dev_.get(), table_dev_.get(),
                                                                       out_dev_.get(), spans);
      ECO_CUDA_CHECK_LAUNCH();
    }
    const int forward_threads = std::min(kForwardThreads, (g.nControls() + kWarp - 1) / kWarp * kWarp);
    forwardKernel<<<batch, forward_threads, 0, stream_>>>(vp_dev_.get(), g, packed_layout_, out_layout_,
                                                          packed_dev_.get(), out_dev_.get(), spans);
    ECO_CUDA_CHECK_LAUNCH();
  }

  cudaGraphExec_t graphFor(int batch) {
    const auto it = graphs_.find(batch);
    if (it != graphs_.end()) return it->second;
    cudaGraph_t graph = nullptr;
    ECO_CUDA_CHECK(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal));
    try {
      enqueueSteps(batch);
    } catch (...) {
      cudaStreamEndCapture(stream_, &graph);
      if (graph) cudaGraphDestroy(graph);
      throw;
    }
    ECO_CUDA_CHECK(cudaStreamEndCapture(stream_, &graph));
    cudaGraphExec_t exec = nullptr;
    const cudaError_t e = cudaGraphInstantiate(&exec, graph, 0);
    cudaGraphDestroy(graph);
    ECO_CUDA_CHECK(e);
    graphs_.emplace(batch, exec);
    return exec;
  }

  void solvePacked(const dp::HorizonProblem* problems, int batch, dp::Policy* out) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    reserve(batch);
    for (int i = 0; i < batch; ++i) {
      pack(problems[i], packed_host_.get() + static_cast<size_t>(i) * packed_layout_.stride);
    }
    const cudaGraphExec_t exec = graphFor(batch);
    ECO_CUDA_CHECK(cudaMemcpyAsync(packed_dev_.get(), packed_host_.get(), packed_layout_.stride * batch,
                                   cudaMemcpyHostToDevice, stream_));
    ECO_CUDA_CHECK(cudaEventRecord(start_, stream_));
    ECO_CUDA_CHECK(cudaGraphLaunch(exec, stream_));
    ECO_CUDA_CHECK(cudaEventRecord(stop_, stream_));
    const OutLayout& ol = out_layout_;
    const size_t records_end = ol.records + static_cast<size_t>(batch) * sizeof(ForwardRecord);
    const size_t from = keepTables() || hostLayer() < 0 ? ol.records : ol.records - batch * ol.layer_bytes;
    const size_t to = keepTables() ? ol.tables + ol.stride * batch : records_end;
    ECO_CUDA_CHECK(cudaMemcpyAsync(out_host_.get() + from, out_dev_.get() + from, to - from, cudaMemcpyDeviceToHost,
                                   stream_));
    const auto t1 = Clock::now();
    ECO_CUDA_CHECK(cudaStreamSynchronize(stream_));
    const auto t2 = Clock::now();
    float graph_ms = 0.0f;
    ECO_CUDA_CHECK(cudaEventElapsedTime(&graph_ms, start_, stop_));
    unsigned long long forward_begin = ~0ull, forward_end = 0;  // the forward kernel's span over the batch
    const int ns = grid_.nStates();
    for (int i = 0; i < batch; ++i) {
      const dp::HorizonProblem& p = problems[i];
      dp::Policy& pol = out[i];
      unsigned char* host = out_host_.get();
      if (keepTables()) {
        pol.resize(p.grid, p.n_steps);
        parallelCopy(pol.cost_to_go.data(), jOf(host, ol, i, 0, ns), (p.n_steps + 1) * ns * sizeof(float));
        parallelCopy(pol.control.data(), muOf(host, ol, i, 0, ns), p.n_steps * ns * sizeof(std::int16_t));
      } else {
        const int layer = hostLayerFor(p);
        pol.resizeOneLayer(p.grid, p.n_steps, layer);
        if (layer >= 0) std::memcpy(pol.cost_to_go.data(), hostLayerOf(host, ol, i), ns * sizeof(float));
      }
      const ForwardRecord& r = *recordOf(host, ol, i);
      dp::applyForwardSummary(r.summary, &pol);
      forward_begin = std::min(forward_begin, r.begin_ns);
      forward_end = std::max(forward_end, r.end_ns);
    }
    const double forward_ms = 1e-6 * static_cast<double>(forward_end - forward_begin);
    Profile& profile = profiles_[batch];
    profile.add(std::chrono::duration<double, std::milli>(t1 - t0).count(),
                 std::chrono::duration<double, std::milli>(t2 - t1).count(), graph_ms, forward_ms,
                 std::chrono::duration<double, std::milli>(Clock::now() - t2).count(), to - from);
    if (profiling_) addSpans(&profile);
  }


  // Where a solve's time goes, per batch size (ECO_CUDA_PROFILE=1 prints the means when the solver is
  // destroyed).
  struct Profile {
    long calls = 0;
    double enqueue_ms = 0, wait_ms = 0, graph_ms = 0, forward_ms = 0, unpack_ms = 0, download_bytes = 0;
    std::vector<double> span_us;  // per kernel slot: the sum of its spans
    std::vector<long> span_calls;
    double chain_us = 0;  // from initKernel's first block start to the forward kernel's end
    void addSpans(const unsigned long long* spans, int slots) {
      span_us.resize(slots);
      span_calls.resize(slots);
      for (int i = 0; i < slots; ++i) {
        if (spans[slots + i] < spans[i]) continue;  // the kernel had no block at work (a step beyond n_steps)
        span_us[i] += 1e-3 * static_cast<double>(spans[slots + i] - spans[i]);
        ++span_calls[i];
      }
      chain_us += 1e-3 * static_cast<double>(spans[2 * slots - 1] - spans[0]);
    }
    void add(double enq, double wait, double graph, double forward, double unpack, size_t bytes) {
      ++calls;
      enqueue_ms += enq;
      wait_ms += wait;
      graph_ms += graph;
      forward_ms += forward;
      unpack_ms += unpack;
      download_bytes += static_cast<double>(bytes);
    }
    void print(const GridSpec& g, int batch) const {
      const double n = static_cast<double>(calls);
      std::fprintf(stderr,
                   "cuda profile, batches of %d, mean of %ld calls [ms]: pack+upload+launch %.3f, wait for device and download %.3f "
                   "(graph on device %.3f, of which forward simulation %.3f; %.0f bytes downloaded), copy into "
                   "Policy %.3f\n",
                   batch, calls, enqueue_ms / n, wait_ms / n, graph_ms / n, forward_ms / n, download_bytes / n, unpack_ms / n);
      if (span_us.empty()) return;
      const auto mean = [&](int slot) { return span_calls[slot] > 0 ? span_us[slot] / span_calls[slot] : 0.0; };
      double kernels_us = 0;
      for (size_t i = 0; i < span_us.size(); ++i) kernels_us += span_us[i] / n;
      std::fprintf(stderr, "cuda kernel spans, mean [us]: init %.1f, transition tables %.1f, forward %.1f, relax k =",
                   mean(kSpanInit), mean(kSpanTransition), mean(kSpanRelax0 + g.n_steps));
      for (int k = 0; k < g.n_steps; ++k) std::fprintf(stderr, " %d: %.1f", k, mean(kSpanRelax0 + k));
      std::fprintf(stderr, "; init start to forward end %.1f, of it between kernels %.1f\n", chain_us / n,
                   chain_us / n - kernels_us);
    }
  };
  std::map<int, Profile> profiles_;  // by batch size

  void addSpans(Profile* profile) {
    const int slots = spanSlots(grid_);
    std::vector<unsigned long long> spans(2 * slots);
    ECO_CUDA_CHECK(cudaMemcpy(spans.data(), spans_dev_.get(), spans.size() * sizeof(spans[0]), cudaMemcpyDeviceToHost));
    profile->addSpans(spans.data(), slots);
  }
  const bool profiling_ = std::getenv("ECO_CUDA_PROFILE") != nullptr;
  DeviceBuffer<unsigned long long> spans_dev_;  // kernel spans, only while profiling
  cudaEvent_t start_ = nullptr;
  cudaEvent_t stop_ = nullptr;

  GridSpec grid_;
  model::VehicleParams vp_;
  PackedLayout packed_layout_;
  OutLayout out_layout_;
  // A relax block's shared memory (RelaxShared): a key per time node, the records, the windows, the count.
  size_t relaxSmemBytes() const {
    return static_cast<size_t>(grid_.n_t) * sizeof(unsigned long long) +
           static_cast<size_t>(grid_.nControls()) * sizeof(ControlRecord) + dp::kGreenWindowFloats * sizeof(float) +
           sizeof(int);
  }
  // Relax blocks of `threads` threads the device keeps resident at once.
  int residentRelaxBlocks(int device, int threads) const {
    int per_sm = 0, sms = 0;
    ECO_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&per_sm, relaxKernel, threads, smem_bytes_));
    ECO_CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
    return std::max(1, per_sm * sms);
  }

  int resident_one_ = 1;   // relax blocks resident at kRelaxThreadsOneProblem threads
  size_t smem_bytes_ = 0;  // a relax block's
  cudaStream_t stream_ = nullptr;
  int capacity_ = 0;
  DeviceBuffer<model::VehicleParams> vp_dev_;
  DeviceBuffer<unsigned char> packed_dev_;
  DeviceBuffer<unsigned char> out_dev_;
  DeviceBuffer<Transition> table_dev_;
  PinnedBuffer packed_host_;
  PinnedBuffer out_host_;
  std::map<int, cudaGraphExec_t> graphs_;  // by batch size
  std::vector<dp::ReachBox> boxes_;        // pack's scratch
};

}  // namespace

std::unique_ptr<dp::DpSolver> makeCudaDpSolver(const dp::GridSpec& grid, const model::VehicleParams& vp) {
  return std::make_unique<CudaDpSolver>(grid, vp);
}

}  // namespace eco::gpu
