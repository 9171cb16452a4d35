# The libraries, each above the ones it links (no cycle):
#   eco_model       INTERFACE  the header-only vehicle/powertrain model (ECO_HD functions), shared with gpu/
#   eco_dp          STATIC     the route and the DP problem, the CPU backends, the route and corridor DPs
#   eco_gpu         STATIC     the CUDA backend (gpu/, CUDA builds only), on eco_dp
#   eco_controller  STATIC     parameters, plant, baseline energy management, the backend factory, the MPC
# Each sub-folder holds one job; its sources are picked up as they are added.
add_library(eco_model INTERFACE)
target_include_directories(eco_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(eco_model INTERFACE cxx_std_17)

file(GLOB ECO_DP_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/route/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dp/*.cpp)
add_library(eco_dp STATIC ${ECO_DP_SOURCES})
target_link_libraries(eco_dp PUBLIC eco_model OpenMP::OpenMP_CXX Threads::Threads hwy::hwy)

file(GLOB ECO_CONTROLLER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/params/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plant/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backend/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc/*.cpp)
add_library(eco_controller STATIC ${ECO_CONTROLLER_SOURCES})
target_link_libraries(eco_controller PUBLIC eco_dp Eigen3::Eigen Boost::program_options)
target_compile_definitions(eco_controller PUBLIC ECO_DATA_DIR="${ECO_DATA_DIR}" ECO_CONFIG_DIR="${ECO_CONFIG_DIR}")
if(ECO_HAS_CUDA)
  # makeSolver(kCuda) (backend/solver_factory.cpp) builds the CUDA backend of gpu/.
  target_compile_definitions(eco_controller PUBLIC ECO_HAS_CUDA=1)
  target_link_libraries(eco_controller PUBLIC eco_gpu)
endif()
