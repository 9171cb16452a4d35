# eco_gpu: the CUDA backend of the DP solver. It needs only headers of controller/ (the model and the
# DP's ECO_HD transition functions), so the kernels compile the very code the CPU solvers run.
add_library(eco_gpu STATIC
  cuda_dp_solver.cu
  device_probe.cu)
target_include_directories(eco_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The host side uses eco_controller (problem checks, finishPolicy): a cycle of static libraries, which
# CMake resolves by repeating them on the link line.
target_link_libraries(eco_gpu PUBLIC eco_model PRIVATE eco_controller CUDA::cudart_static OpenMP::OpenMP_CXX)
# -fmad=false: no fused multiply-add, matching the host's -ffp-contract=off, so the CUDA and CPU
# backends round every operation alike and give the same cost-to-go.
target_compile_options(eco_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-fmad=false --expt-relaxed-constexpr -Xptxas=-v -lineinfo -Xcompiler=-fopenmp>)
set_target_properties(eco_gpu PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
# makeSolver(kCuda) in eco_controller calls into eco_gpu.
target_compile_definitions(eco_controller PUBLIC ECO_HAS_CUDA=1)
target_link_libraries(eco_controller PUBLIC eco_gpu)
