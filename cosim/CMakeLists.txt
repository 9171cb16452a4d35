# cosim/: the SUMO bridge.
#
# eco_cosim_core: everything that needs no SUMO (the TrafficSim interface, the scripted sim, the SPaT
#   forecast, the route geometry, the plant adapter and the controllers), so its unit tests run without
#   SUMO's libraries loaded.
# eco_cosim: the two SUMO implementations and the scenario runner. libsumo and libtraci share one header set
#   whose namespace is picked by the LIBTRACI macro, so each lives in its own translation unit (libsumo_sim.cpp without it,
#   traci_sim.cpp with it, via libtraci.h) and nothing SUMO-specific leaks into our headers. The two shared
#   libraries export a few identical symbols (tcpip::Socket, the TraCI data types); they come from the same
#   SUMO sources, so whichever the loader binds is the same code (see cosim/README.md for the check).
# pugixml (libpugixml-dev) reads the user's .sumocfg, route and additional files and writes the ego's vType.
find_package(pugixml REQUIRED)
add_library(eco_cosim_core STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/scripted_sim.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spat_forecast.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spat_history.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spat_feed.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spat_feed_sources.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/route_geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/ego_plant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/controllers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/dp_mpc_controller.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/eco_approach.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/leader_follow.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/lane_choice.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/signal_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/oracle_timings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/interrupt.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/sumo_args.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/sumo_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/runner/ego_setup.cpp)
target_include_directories(eco_cosim_core PUBLIC ${CMAKE_SOURCE_DIR})
# nlohmann-json also reads and writes the SPaT feed (spat_feed.cpp).
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(eco_cosim_core PUBLIC eco_controller PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json)

# Client-only (no libsumo, see sumo_client.cmake): libsumo_absent.cpp stands in for libsumo_sim.cpp and the
# runner launches ECO_SUMO_SERVER over libtraci.
if(ECO_SUMO_EMBEDDED)
  add_library(eco_cosim STATIC
    ${CMAKE_CURRENT_SOURCE_DIR}/libsumo_sim.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/traci_sim.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/traci_timeouts.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/runner/scenario.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/runner/sumo_start.cpp)
  target_link_libraries(eco_cosim PUBLIC eco_cosim_core SUMO::libsumocpp SUMO::libtracicpp)
  set(ECO_SUMO_SERVER sumo)
else()
  add_library(eco_cosim STATIC
    ${CMAKE_CURRENT_SOURCE_DIR}/libsumo_absent.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/traci_sim.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/traci_timeouts.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/runner/scenario.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/runner/sumo_start.cpp)
  target_link_libraries(eco_cosim PUBLIC eco_cosim_core SUMO::libtracicpp)
endif()
# nlohmann-json (nlohmann-json3-dev) writes summary.json.
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(eco_cosim PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(eco_cosim PUBLIC ECO_SUMO_HOME="${ECO_SUMO_HOME}"
  PRIVATE ECO_CORRIDORS_DIR="${CMAKE_BINARY_DIR}/sumo_networks" ECO_SUMO_SERVER="${ECO_SUMO_SERVER}")

# The cosim tests need eco_cosim, so they live in tests/cosim/ with their own executables (label cosim).
if(EXISTS ${CMAKE_SOURCE_DIR}/tests/cosim/CMakeLists.txt)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/cosim ${CMAKE_BINARY_DIR}/tests/cosim)
endif()
