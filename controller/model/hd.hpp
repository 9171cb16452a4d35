#pragma once
// ECO_HD marks every function the DP evaluates. Under nvcc it is a host+device inline function, under
// g++ a plain inline one, so the CPU solvers and the CUDA kernels compile the very same source.
// Functions marked ECO_HD use no heap, no exceptions, no virtual calls and no std:: containers.
#if defined(__CUDACC__)
#define ECO_HD __host__ __device__ inline
#else
#define ECO_HD inline
#endif
