# eco_gpu: the CUDA backend of the DP solver and of the corridor DP's recursion, on eco_dp: the kernels compile
# the model's and the DP's ECO_HD functions (the very code the CPU backends run), and the host side uses eco_dp's
# problem checks and finishPolicy. eco_controller's backend factory links it (controller/CMakeLists.txt).
add_library(eco_gpu STATIC
  cuda_dp_solver.cu
  cuda_corridor_dp.cu
  device_probe.cu)
target_include_directories(eco_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eco_gpu PUBLIC eco_dp PRIVATE CUDA::cudart_static OpenMP::OpenMP_CXX)
# The hook's declarations (dp/cuda_hook.hpp) exist only with ECO_HAS_CUDA.
target_compile_definitions(eco_gpu PRIVATE ECO_HAS_CUDA=1)
# -fmad=false: no fused multiply-add, matching the host's -ffp-contract=off, so the CUDA and CPU
# backends round every operation alike and give the same cost-to-go.
target_compile_options(eco_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-fmad=false --expt-relaxed-constexpr -Xptxas=-v -lineinfo -Xcompiler=-fopenmp>)
set_target_properties(eco_gpu PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
