#pragma once
// Checks every CUDA runtime call and kernel launch; a failure throws with the call, the file and line
// and CUDA's own message, so that a co-simulation can fall back or stop cleanly instead of exiting.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace eco::gpu {

class CudaError : public std::runtime_error {
 public:
  CudaError(cudaError_t code, const std::string& what) : std::runtime_error(what), code_(code) {}
  cudaError_t code() const { return code_; }

 private:
  cudaError_t code_;
};

inline void cudaCheck(cudaError_t code, const char* call, const char* file, int line) {
  if (code != cudaSuccess) {
    throw CudaError(code, std::string("CUDA error ") + cudaGetErrorName(code) + " (" + cudaGetErrorString(code) +
                              ") in " + call + " at " + file + ":" + std::to_string(line));
  }
}

}  // namespace eco::gpu

#define ECO_CUDA_CHECK(call) ::eco::gpu::cudaCheck((call), #call, __FILE__, __LINE__)
// After a kernel launch: launch-configuration errors now, execution errors at the next sync.
#define ECO_CUDA_CHECK_LAUNCH() ::eco::gpu::cudaCheck(cudaGetLastError(), "kernel launch", __FILE__, __LINE__)
