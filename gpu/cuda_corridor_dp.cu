// The corridor DP's backward recursion on an NVIDIA GPU (dp/corridor_relax.hpp, CorridorDp::setRelax).
//
// stationKernel, once per station from the route's end backwards: a block holds kTimeLanes time nodes of one speed
// node, a warp per group of its timed steps (group g tries the steps g, g + kStepGroups, ...): the candidates of
// dp/corridor_cell.hpp (the moving step's interpolation, the green test and the stop-and-wait departure at a
// signal), each group's running minimum, then the minimum of the groups'. A warp's threads are neighbouring time
// nodes trying one step (a broadcast) and reading neighbouring J_{s+1} entries. The CPU takes the minimum over the
// same candidates in ascending control index; the minimum of floats is the same in any order but for the sign of a
// zero, and no candidate is -0 (J at the route's end is +0 or more, every cost a sum with a step's positive time
// cost), so with the same functions compiled without FMA contraction (-fmad=false, the host -ffp-contract=off) J is
// the CPU's to the bit. Groups of steps, not one thread trying them all: a node has up to 69 steps, and one thread
// waiting on one J_{s+1} read after another took 13.1 ms a solve of urban from its start (750 stations) on an H200,
// the groups 4.1 ms (21 Dec 2026).
//
// Data movement: the timed steps and the vehicle once (setSteps: they depend on neither the time nor the
// signals); per solve one host->device copy of the windows and J at the route's end, the launches on one stream,
// and the value table back into pinned host memory while the recursion goes on: after every kDownloadStations
// stations a second stream copies the layers finished since (the stations go backwards, so the table comes back
// from its end). Device and pinned buffers are allocated once and grown only when a solve needs more.
#include <cuda_runtime.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda_check.hpp"
#include "dp/corridor_cell.hpp"
#include "dp/corridor_relax.hpp"
#include "dp/cuda_hook.hpp"

namespace eco::gpu {

namespace {

constexpr int kTimeLanes = 32;         // time nodes of a block: a warp's lanes
constexpr int kStepGroups = 8;         // warps of a block, each trying every kStepGroups-th step of the node
constexpr int kDownloadStations = 64;  // layers per device->host copy (about 4 MB on urban's paper-grid axis)

// One candidate of step st from time node it (dp/corridor_cell.hpp); kInfeasibleCost where the step has none.
__device__ float stepCandidate(const model::VehicleParams& vp, const dp::GridSpec& g, const dp::CorridorWait& wait,
                               const dp::CorridorStep& st, const route::GreenWindow* windows, int n_windows,
                               int signal, const float* j_next, int it) {
  if (!dp::corridorStepInside(st, g.n_t)) return dp::kInfeasibleCost;
  const float a = dp::corridorArrival_s(g.dt_grid_s, it, st);
  if (signal && st.stops) {  // stop at the line, leave at the next green
    const int w = dp::windowEndingAfter(windows, n_windows, 0, a);
    return dp::corridorStopCandidate(j_next, vp, g, wait, st, a, dp::windowDeparture_s(windows, n_windows, w, a));
  }
  if (it >= dp::corridorMoveEnd(st, g.n_t)) return dp::kInfeasibleCost;
  if (signal && !dp::windowGreen(windows, n_windows, dp::windowEndingAfter(windows, n_windows, 0, a), a)) {
    return dp::kInfeasibleCost;
  }
  return dp::corridorMoveCandidate(j_next, dp::cellRows(g, st.iv_next, st.fv_next, 0, 0.0f), st, it);
}

// J at station s from J at s + 1 (j_next) for every (speed, time) node; begin: the station's n_v + 1 offsets
// into steps; windows: the signal's at s + 1 (n_windows of them; none where no signal).
__global__ void __launch_bounds__(kTimeLanes * kStepGroups)
    stationKernel(const model::VehicleParams* vp, dp::GridSpec g, dp::CorridorWait wait, const dp::CorridorStep* steps,
                  const int* begin, const route::GreenWindow* windows, int n_windows, int signal,
                  const float* j_next, float* j_here) {
  __shared__ float group_best[kStepGroups][kTimeLanes];
  const int lane = static_cast<int>(threadIdx.x), group = static_cast<int>(threadIdx.y);
  const int it = static_cast<int>(blockIdx.x) * kTimeLanes + lane;
  const int iv = static_cast<int>(blockIdx.y);
  float best = dp::kInfeasibleCost;
  if (it < g.n_t) {
    for (int i = begin[iv] + group; i < begin[iv + 1]; i += kStepGroups) {
      best = dp::lowerCost(best, stepCandidate(*vp, g, wait, steps[i], windows, n_windows, signal, j_next, it));
    }
  }
  group_best[group][lane] = best;
  __syncthreads();
  if (group != 0 || it >= g.n_t) return;
  for (int k = 1; k < kStepGroups; ++k) best = dp::lowerCost(best, group_best[k][lane]);
  j_here[static_cast<size_t>(iv) * g.n_t + it] = best;
}

struct DeviceDeleter {
  void operator()(void* p) const { cudaFree(p); }
};
struct PinnedDeleter {
  void operator()(void* p) const { cudaFreeHost(p); }
};
template <typename T>
using DeviceBuffer = std::unique_ptr<T, DeviceDeleter>;
template <typename T>
using PinnedBuffer = std::unique_ptr<T, PinnedDeleter>;

template <typename T>
DeviceBuffer<T> deviceAlloc(size_t count) {
  void* p = nullptr;
  ECO_CUDA_CHECK(cudaMalloc(&p, std::max<size_t>(count, 1) * sizeof(T)));
  return DeviceBuffer<T>(static_cast<T*>(p));
}

template <typename T>
PinnedBuffer<T> pinnedAlloc(size_t count) {
  void* p = nullptr;
  ECO_CUDA_CHECK(cudaMallocHost(&p, std::max<size_t>(count, 1) * sizeof(T)));
  return PinnedBuffer<T>(static_cast<T*>(p));
}

// Where one station's windows lie in the solve's flat window array.
struct WindowSpan {
  int first = 0, count = 0;
};

class CudaCorridorRelax final : public dp::CorridorRelax {
 public:
  CudaCorridorRelax() {
    std::string why;
    if (!cudaDeviceAvailable(&why)) throw std::runtime_error("backend cuda: " + why);
    ECO_CUDA_CHECK(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
    ECO_CUDA_CHECK(cudaStreamCreateWithFlags(&copy_stream_, cudaStreamNonBlocking));
    ECO_CUDA_CHECK(cudaEventCreateWithFlags(&layers_done_, cudaEventDisableTiming));
  }

  ~CudaCorridorRelax() override {
    if (layers_done_) cudaEventDestroy(layers_done_);
    if (copy_stream_) cudaStreamDestroy(copy_stream_);
    if (stream_) cudaStreamDestroy(stream_);
  }

  void setSteps(const dp::CorridorSteps& steps, const model::VehicleParams& vp) override {
    n_v_ = steps.n_v;
    wait_ = steps.wait;
    signal_ = steps.signal;
    begin_dev_ = deviceAlloc<int>(steps.begin.size());
    steps_dev_ = deviceAlloc<dp::CorridorStep>(steps.steps.size());
    vp_dev_ = deviceAlloc<model::VehicleParams>(1);
    ECO_CUDA_CHECK(cudaMemcpy(begin_dev_.get(), steps.begin.data(), steps.begin.size() * sizeof(int),
                              cudaMemcpyHostToDevice));
    ECO_CUDA_CHECK(cudaMemcpy(steps_dev_.get(), steps.steps.data(), steps.steps.size() * sizeof(dp::CorridorStep),
                              cudaMemcpyHostToDevice));
    ECO_CUDA_CHECK(cudaMemcpy(vp_dev_.get(), &vp, sizeof vp, cudaMemcpyHostToDevice));
  }

  const float* solve(const dp::CorridorSolveInput& in) override {
    if (!steps_dev_ || in.grid.n_v != n_v_) {
      throw std::invalid_argument("backend cuda: corridor DP solved before setSteps");
    }
    const int n_st = in.last_station - in.first_station + 1;
    const size_t layer = static_cast<size_t>(in.grid.n_v) * in.grid.n_t;
    packWindows(in);
    reserveTable(layer * n_st);
    ECO_CUDA_CHECK(cudaMemcpyAsync(windows_dev_.get(), windows_host_.get(), n_windows_ * sizeof(route::GreenWindow),
                                   cudaMemcpyHostToDevice, stream_));
    float* end_host = table_host_.get() + layer * (n_st - 1);
    std::copy(in.j_end, in.j_end + layer, end_host);
    ECO_CUDA_CHECK(cudaMemcpyAsync(table_dev_.get() + layer * (n_st - 1), end_host, layer * sizeof(float),
                                   cudaMemcpyHostToDevice, stream_));
    enqueueStations(in, layer);
    ECO_CUDA_CHECK(cudaStreamSynchronize(copy_stream_));
    ECO_CUDA_CHECK(cudaStreamSynchronize(stream_));
    return table_host_.get();
  }

 private:
  // The windows of every solved signal into windows_host_ (grown), their spans into spans_.
  void packWindows(const dp::CorridorSolveInput& in) {
    const int n_steps = in.last_station - in.first_station;
    spans_.assign(n_steps, WindowSpan{});
    size_t n = 0;
    for (int k = 0; k < n_steps; ++k) {
      if (signal_[in.first_station + k]) n += (*in.windows)[k].size();
    }
    if (n > windows_capacity_) {
      windows_host_ = pinnedAlloc<route::GreenWindow>(n);
      windows_dev_ = deviceAlloc<route::GreenWindow>(n);
      windows_capacity_ = n;
    }
    n_windows_ = 0;
    for (int k = 0; k < n_steps; ++k) {
      if (!signal_[in.first_station + k]) continue;
      const std::vector<route::GreenWindow>& w = (*in.windows)[k];
      spans_[k] = WindowSpan{static_cast<int>(n_windows_), static_cast<int>(w.size())};
      std::copy(w.begin(), w.end(), windows_host_.get() + n_windows_);
      n_windows_ += w.size();
    }
  }

  void reserveTable(size_t table_floats) {
    if (table_floats <= table_capacity_) return;
    table_dev_ = deviceAlloc<float>(table_floats);
    table_host_ = pinnedAlloc<float>(table_floats);
    table_capacity_ = table_floats;
  }

  // The stations' kernels on stream_, last - 1 down to first, and the copies of their layers on copy_stream_.
  void enqueueStations(const dp::CorridorSolveInput& in, size_t layer) {
    const dp::GridSpec g = in.grid;
    const dim3 blocks((g.n_t + kTimeLanes - 1) / kTimeLanes, g.n_v), threads(kTimeLanes, kStepGroups);
    const int n_st = in.last_station - in.first_station + 1;
    int copied_from = n_st - 1;  // layers copied_from .. n_st - 1 are on the host
    for (int s = in.last_station - 1; s >= in.first_station; --s) {
      const int k = s - in.first_station;
      const WindowSpan span = spans_[k];
      const route::GreenWindow* windows = span.count > 0 ? windows_dev_.get() + span.first : nullptr;
      stationKernel<<<blocks, threads, 0, stream_>>>(
          vp_dev_.get(), g, wait_, steps_dev_.get(), begin_dev_.get() + static_cast<size_t>(s) * (n_v_ + 1), windows,
          span.count, signal_[s], table_dev_.get() + layer * (k + 1), table_dev_.get() + layer * k);
      ECO_CUDA_CHECK_LAUNCH();
      if (copied_from - k == kDownloadStations || k == 0) {
        ECO_CUDA_CHECK(cudaEventRecord(layers_done_, stream_));
        ECO_CUDA_CHECK(cudaStreamWaitEvent(copy_stream_, layers_done_, 0));
        const size_t at = layer * k, floats = layer * (copied_from - k);
        ECO_CUDA_CHECK(cudaMemcpyAsync(table_host_.get() + at, table_dev_.get() + at, floats * sizeof(float),
                                       cudaMemcpyDeviceToHost, copy_stream_));
        copied_from = k;
      }
    }
  }

  int n_v_ = 0;
  dp::CorridorWait wait_{};
  std::vector<std::uint8_t> signal_;  // per station s: a signal at s + 1
  cudaStream_t stream_ = nullptr;
  cudaStream_t copy_stream_ = nullptr;
  cudaEvent_t layers_done_ = nullptr;
  DeviceBuffer<model::VehicleParams> vp_dev_;
  DeviceBuffer<int> begin_dev_;
  DeviceBuffer<dp::CorridorStep> steps_dev_;
  DeviceBuffer<float> table_dev_;
  PinnedBuffer<float> table_host_;
  size_t table_capacity_ = 0;
  DeviceBuffer<route::GreenWindow> windows_dev_;
  PinnedBuffer<route::GreenWindow> windows_host_;
  size_t windows_capacity_ = 0, n_windows_ = 0;
  std::vector<WindowSpan> spans_;  // per solved station (s - first): its windows in windows_dev_
};

}  // namespace

std::unique_ptr<dp::CorridorRelax> makeCudaCorridorRelax() { return std::make_unique<CudaCorridorRelax>(); }

}  // namespace eco::gpu
