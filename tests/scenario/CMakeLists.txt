# CTest scenario checks (label scenario): real co-simulations, each one `ecodrive run` judged by
# check_scenario.py from its summary.json (complete; zero collisions, teleports and red-light violations; SoC in
# its window), plus one check per (corridor, density) that dp-mpc burns less SoC-corrected fuel than baseline.
#
# Runs: smoke at densities none and medium for baseline, glosa, eco-approach and dp-mpc; urban at light density for baseline
# and dp-mpc. All in strict mode (SUMO's safe-speed and red-light checks off for the commanded ego, so the
# controller alone keeps it legal and safe). dp-mpc's SoC must also end within 0.02 of its start: on
# smoke it runs on the paper grid, the default (on the coarse grid's SoC axis smoke at medium density ends 0.036
# low); urban runs on the coarse grid with the paper's 26 SoC nodes (on the coarse grid's 6, whose neutrality
# threshold lies half a node, 0.05, below the target, urban at light density ended 0.042 low), so the label stays
# well inside 15 minutes on the 2-core machine (measured: smoke runs 1-2 s, 20-40 s for dp-mpc on the paper grid, urban dp-mpc ~5 s). Seed 42
# (the run's default).
#
# Added from tests/CMakeLists.txt only with ECO_HAS_SUMO; they also need the co-simulation (eco_cosim, which
# gives `ecodrive run`) and the built corridors (target `corridors`, part of ALL).
if(NOT TARGET eco_cosim OR NOT TARGET ecodrive OR NOT TARGET corridors)
  message(STATUS "ecodrive: the co-simulation or the corridors are not built; scenario checks skipped")
  return()
endif()
find_program(ECO_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ECO_SYSTEM_PYTHON)
  message(STATUS "ecodrive: /usr/bin/python3 not found; scenario checks skipped")
  return()
endif()

set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario.py)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
# One run: test scenario.<corridor>.<density>.<controller>, also the fixture of the same name; further
# arguments go to `ecodrive run`.
function(eco_scenario_run corridor density controller)
  set(name scenario.${corridor}.${density}.${controller})
  set(checks)
  if(controller STREQUAL "dp-mpc")
    set(checks --soc-end-within 0.02)
  endif()
  add_test(NAME ${name}
           COMMAND ${ECO_SYSTEM_PYTHON} ${check} run --ecodrive $<TARGET_FILE:ecodrive> --work ${work}
                   --corridor ${corridor} --density ${density} --controller ${controller} --seed 42 --strict
                   --ini ${CMAKE_SOURCE_DIR}/config/vehicle.ini ${checks} -- ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS scenario TIMEOUT 600 FIXTURES_SETUP ${name}
                       ENVIRONMENT SUMO_HOME=/usr/share/sumo)
endfunction()

# dp-mpc against baseline on one (corridor, density); needs both runs (fixtures: ctest runs them first).
function(eco_scenario_saving corridor density)
  set(name scenario.${corridor}.${density}.saving)
  add_test(NAME ${name} COMMAND ${ECO_SYSTEM_PYTHON} ${check} saving --dir ${work}/${corridor}/${density}
                                --controller dp-mpc --baseline baseline)
  set_tests_properties(${name} PROPERTIES LABELS scenario TIMEOUT 60 FIXTURES_REQUIRED
                       "scenario.${corridor}.${density}.baseline;scenario.${corridor}.${density}.dp-mpc")
endfunction()

foreach(density none medium)
  foreach(controller baseline glosa)
    eco_scenario_run(smoke ${density} ${controller} --grid coarse)
  endforeach()
  eco_scenario_run(smoke ${density} dp-mpc)
  eco_scenario_saving(smoke ${density})
endforeach()
# eco-approach (no DP: seconds) on smoke, and its saving against the baseline with no traffic.
foreach(density none medium)
  eco_scenario_run(smoke ${density} eco-approach)
endforeach()
add_test(NAME scenario.smoke.none.eco-approach.saving
         COMMAND ${ECO_SYSTEM_PYTHON} ${check} saving --dir ${work}/smoke/none --controller eco-approach
                 --baseline baseline)
set_tests_properties(scenario.smoke.none.eco-approach.saving PROPERTIES LABELS scenario TIMEOUT 60 FIXTURES_REQUIRED
                     "scenario.smoke.none.baseline;scenario.smoke.none.eco-approach")
# The oracle (the whole-trip DP on the paper grid with a 1 s time axis: ~4 s on smoke) against dp-mpc with no
# traffic, both pricing time by the same gamma alone (0.8, the objective check's; dp-mpc without its arrival
# target, --trip-time-budget none): no red, and no more cost of the objective both minimise. The paper grid's 2 s
# axis, fixed at the oracle's one solve, rounds a green's start by up to half a node against it: 81.20 there
# against dp-mpc's 81.11 (80.63 on 1 s).
function(eco_scenario_gamma_run controller)
  set(name scenario.smoke.none.gamma.${controller})
  add_test(NAME ${name}
           COMMAND ${ECO_SYSTEM_PYTHON} ${check} run --ecodrive $<TARGET_FILE:ecodrive> --work ${work} --tag gamma
                   --corridor smoke --density none --controller ${controller} --seed 42 --strict
                   --ini ${CMAKE_SOURCE_DIR}/config/vehicle.ini -- --gamma 0.8 ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS scenario TIMEOUT 600 FIXTURES_SETUP ${name}
                       ENVIRONMENT SUMO_HOME=/usr/share/sumo)
endfunction()
eco_scenario_gamma_run(oracle --grid 35,26,80,23,30)
eco_scenario_gamma_run(dp-mpc --trip-time-budget none)
add_test(NAME scenario.smoke.none.gamma.oracle.objective
         COMMAND ${ECO_SYSTEM_PYTHON} ${check} objective --dir ${work}/smoke/none.gamma --controller oracle
                 --reference dp-mpc)
set_tests_properties(scenario.smoke.none.gamma.oracle.objective PROPERTIES LABELS scenario TIMEOUT 60
                     FIXTURES_REQUIRED "scenario.smoke.none.gamma.dp-mpc;scenario.smoke.none.gamma.oracle")
foreach(controller baseline dp-mpc)
  eco_scenario_run(urban light ${controller} --grid 14,26,20,11,5)
endforeach()
eco_scenario_saving(urban light)
