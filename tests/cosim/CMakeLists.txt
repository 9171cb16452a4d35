# Tests of the SUMO bridge (cosim/). Added from cosim/CMakeLists.txt, so only when SUMO is found.
#   test_cosim_spat, test_spat_feed, test_cosim_scripted, test_ego_plant, test_eco_approach, test_lane_choice: no SUMO
#   at run time (eco_cosim_core), label unit.
#   test_cosim_sumo: the integration test on tests/data/cosim_straight (libsumo and libtraci), label cosim.

# The tiny test network, built by netconvert into the build tree (generated, never committed).
set(ECO_COSIM_TEST_NET_SRC ${CMAKE_SOURCE_DIR}/tests/data/cosim_straight)
set(ECO_COSIM_TEST_NET_DIR ${CMAKE_BINARY_DIR}/tests/data/cosim_straight)
set(net_sources straight.nod.xml straight.edg.xml straight.con.xml straight.tll.xml)
if(ECO_SUMO_NETWORKS)  # the client-only build without netconvert: prebuilt (cosim/sumo_client.cmake)
  eco_prebuilt_network(straight ${ECO_COSIM_TEST_NET_DIR}/straight.net.xml ${ECO_COSIM_TEST_NET_SRC} ${net_sources})
else()
  add_custom_command(
    OUTPUT ${ECO_COSIM_TEST_NET_DIR}/straight.net.xml
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ECO_COSIM_TEST_NET_DIR}
    COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${ECO_SUMO_HOME} ${ECO_NETCONVERT} --no-warnings
            -n ${ECO_COSIM_TEST_NET_SRC}/straight.nod.xml -e ${ECO_COSIM_TEST_NET_SRC}/straight.edg.xml
            -x ${ECO_COSIM_TEST_NET_SRC}/straight.con.xml --tllogic-files ${ECO_COSIM_TEST_NET_SRC}/straight.tll.xml
            --no-turnarounds -o ${ECO_COSIM_TEST_NET_DIR}/straight.net.xml
    DEPENDS ${ECO_COSIM_TEST_NET_SRC}/straight.nod.xml ${ECO_COSIM_TEST_NET_SRC}/straight.edg.xml
            ${ECO_COSIM_TEST_NET_SRC}/straight.con.xml ${ECO_COSIM_TEST_NET_SRC}/straight.tll.xml
    COMMENT "netconvert: cosim test network (tests/data/cosim_straight)")
endif()
add_custom_command(
  OUTPUT ${ECO_COSIM_TEST_NET_DIR}/straight.rou.xml ${ECO_COSIM_TEST_NET_DIR}/straight.sumocfg
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ECO_COSIM_TEST_NET_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${ECO_COSIM_TEST_NET_SRC}/straight.rou.xml ${ECO_COSIM_TEST_NET_SRC}/straight.sumocfg
          ${ECO_COSIM_TEST_NET_DIR}/
  DEPENDS ${ECO_COSIM_TEST_NET_SRC}/straight.rou.xml ${ECO_COSIM_TEST_NET_SRC}/straight.sumocfg)
add_custom_target(eco_cosim_test_net DEPENDS ${ECO_COSIM_TEST_NET_DIR}/straight.net.xml
                  ${ECO_COSIM_TEST_NET_DIR}/straight.rou.xml ${ECO_COSIM_TEST_NET_DIR}/straight.sumocfg)

foreach(name test_cosim_spat test_spat_feed test_cosim_scripted test_ego_plant test_sumo_args test_eco_approach test_lane_choice
             test_input_guards test_oracle_timings)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE eco_cosim_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ECO_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()
target_link_libraries(test_sumo_args PRIVATE pugixml::pugixml)  # reads the vType files it checks

# test_cosim_sumo compares libsumo with libtraci: only where libsumo is built in.
if(ECO_SUMO_EMBEDDED)
  add_executable(test_cosim_sumo ${CMAKE_CURRENT_SOURCE_DIR}/test_cosim_sumo.cpp)
  target_link_libraries(test_cosim_sumo PRIVATE eco_cosim GTest::gtest_main)
  add_dependencies(test_cosim_sumo eco_cosim_test_net)
  target_compile_definitions(test_cosim_sumo PRIVATE ECO_COSIM_TEST_NET_DIR="${ECO_COSIM_TEST_NET_DIR}"
                                                   ECO_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(TARGET corridors)
    add_dependencies(test_cosim_sumo corridors)  # the urban SPaT check runs on the built corridor
  endif()
  gtest_discover_tests(test_cosim_sumo DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cosim
                       ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
endif()

# The scenario runner on the smoke corridor (sumo_networks/, target `corridors`).
add_executable(test_cosim_runner ${CMAKE_CURRENT_SOURCE_DIR}/test_cosim_runner.cpp)
target_link_libraries(test_cosim_runner PRIVATE eco_cosim nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_cosim_runner PRIVATE ECO_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                                   ECO_SUMO_SERVER="${ECO_SUMO_SERVER}")
if(TARGET corridors)
  add_dependencies(test_cosim_runner corridors)
endif()
gtest_discover_tests(test_cosim_runner DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cosim TIMEOUT 600
                     ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})

# SUMO dying mid-run (a TraCI server killed with SIGKILL): a clear error, exit 1, the trace so far kept and
# summary.json with complete: false.
# (ecodrive is defined after cosim/, so no if(TARGET): the generator expression resolves at generate time.)
add_test(NAME cosim_sumo_killed_midrun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sumo_killed_midrun.sh $<TARGET_FILE:ecodrive>
                   ${CMAKE_BINARY_DIR}/sumo_networks/urban ${CMAKE_BINARY_DIR}/tests/cosim/killed_out ${ECO_SUMO_SERVER})
set_tests_properties(cosim_sumo_killed_midrun PROPERTIES LABELS cosim TIMEOUT 120 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})

# The DP options of `ecodrive run` are checked before SUMO starts: a clear error naming the option, non-zero exit.
function(eco_run_option_error name expected)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_option_error.sh $<TARGET_FILE:ecodrive>
                                "${expected}" --corridor smoke --controller dp-mpc --quiet ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS cosim TIMEOUT 60 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
endfunction()
eco_run_option_error(cosim_run_lookahead_shorter_than_horizon "--lookahead-steps / --lookahead-tf: expected 0"
                     --corridor-dp off --lookahead-steps 5)
eco_run_option_error(cosim_run_accel_max_out_of_range "--accel-max 9: expected a finite value in (0, 2.5]" --accel-max 9)
eco_run_option_error(cosim_run_corridor_dp_with_lookahead "--corridor-dp on (the default) and --lookahead-steps: give one or the other"
                     --corridor-dp on --lookahead-steps 80)
eco_run_option_error(cosim_run_trip_time_budget_malformed "--trip-time-budget 'baseline+x%': expected auto, none, seconds"
                     --trip-time-budget baseline+x%)
eco_run_option_error(cosim_run_trip_time_budget_free_flow_malformed "--trip-time-budget 'free-flow5%': expected auto, none, seconds"
                     --trip-time-budget free-flow5%)
eco_run_option_error(cosim_run_trip_time_budget_reference_malformed "--trip-time-budget 'reference5%': expected auto, none, seconds"
                     --trip-time-budget reference5%)
eco_run_option_error(cosim_run_trip_time_budget_reference_without_corridor
                     "--trip-time-budget reference needs --corridor-dp on" --trip-time-budget reference --corridor-dp off)
eco_run_option_error(cosim_run_trip_time_budget_baseline_in_run "only `ecodrive compare` runs a baseline"
                     --trip-time-budget baseline+5%)
eco_run_option_error(cosim_run_trip_time_budget_without_corridor "--trip-time-budget needs --corridor-dp on"
                     --trip-time-budget 300 --corridor-dp off)

# --record-mpc with the corridor DP, replayed by `ecodrive mpc-replay`: the same commands.
add_test(NAME cosim_record_replay_corridor
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_replay.sh $<TARGET_FILE:ecodrive> ${CMAKE_BINARY_DIR}/sumo_networks
                 ${CMAKE_BINARY_DIR}/tests/cosim/record_replay)
set_tests_properties(cosim_record_replay_corridor PROPERTIES LABELS cosim TIMEOUT 300 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})

# --spat-record, then the same dp-mpc run on that feed (--spat-feed): the same summary and trace.
add_test(NAME cosim_spat_feed_replay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spat_feed_replay.sh $<TARGET_FILE:ecodrive> ${CMAKE_BINARY_DIR}/sumo_networks
                 ${CMAKE_BINARY_DIR}/tests/cosim/spat_feed_replay)
set_tests_properties(cosim_spat_feed_replay PROPERTIES LABELS cosim TIMEOUT 300 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
# A feed that is missing or has a bad line, and a bad staleness limit: errors before SUMO starts.
eco_run_option_error(cosim_run_spat_feed_missing "--spat-feed /nonexistent/feed.jsonl: /nonexistent/feed.jsonl"
                     --spat-feed /nonexistent/feed.jsonl)
eco_run_option_error(cosim_run_spat_feed_bad_line "bad_feed.jsonl:2: states[0].state-time-speed[0].eventState = \"purple\""
                     --spat-feed ${CMAKE_CURRENT_SOURCE_DIR}/bad_feed.jsonl)
eco_run_option_error(cosim_run_spat_feed_max_age "--spat-feed-max-age" --spat-feed-max-age 0)
eco_run_option_error(cosim_run_spat_record_unwritable "--spat-record /nonexistent/dir/x.jsonl: /nonexistent/dir/x.jsonl: cannot write"
                     --spat-record /nonexistent/dir/x.jsonl)

# A user's scenario taken as written (tests/data/user_scenario): its own additional file of fixed-time
# programs, an EXTRA additional file and the step length given by --sumo-arg, for baseline and dp-mpc
# (coarse grid); and the ego's id and vType checked before SUMO starts.
find_program(ECO_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ECO_SYSTEM_PYTHON3)
  set(eco_user_scenario_args --ecodrive $<TARGET_FILE:ecodrive> --src ${CMAKE_SOURCE_DIR}/tests/data/user_scenario
      --net ${ECO_COSIM_TEST_NET_DIR}/straight.net.xml --work ${CMAKE_BINARY_DIR}/tests/cosim/user_scenario)
  foreach(controller baseline dp-mpc)
    add_test(NAME cosim_user_scenario.${controller}
             COMMAND ${ECO_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_user_scenario.py run
                     --controller ${controller} ${eco_user_scenario_args})
  endforeach()
  add_test(NAME cosim_user_scenario.errors
           COMMAND ${ECO_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_user_scenario.py errors ${eco_user_scenario_args})
  set_tests_properties(cosim_user_scenario.baseline cosim_user_scenario.dp-mpc cosim_user_scenario.errors PROPERTIES
                       LABELS cosim TIMEOUT 300 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
endif()

# A TraCI peer that accepts and never answers, and a SUMO frozen mid-run (SIGSTOP): an error naming host:port
# after --sumo-timeout, never a hang.
add_test(NAME cosim_traci_peer_silent
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/traci_peer_silent.sh $<TARGET_FILE:ecodrive>
                 ${CMAKE_BINARY_DIR}/sumo_networks/urban ${CMAKE_BINARY_DIR}/tests/cosim/peer_silent)
set_tests_properties(cosim_traci_peer_silent PROPERTIES LABELS cosim TIMEOUT 120 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})

# SIGTERM, SIGINT, SIGHUP during `run` (and SIGTERM during `compare`): complete: false with the reason, the
# trace whole, exit 128 + signal.
foreach(sig TERM INT HUP)
  add_test(NAME cosim_run_interrupted_${sig}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_interrupted.sh $<TARGET_FILE:ecodrive>
                   ${CMAKE_BINARY_DIR}/sumo_networks/urban ${CMAKE_BINARY_DIR}/tests/cosim/interrupted_${sig} ${sig} run)
  set_tests_properties(cosim_run_interrupted_${sig} PROPERTIES LABELS cosim TIMEOUT 180 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
endforeach()
add_test(NAME cosim_compare_interrupted_TERM
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_interrupted.sh $<TARGET_FILE:ecodrive>
                 ${CMAKE_BINARY_DIR}/sumo_networks/urban ${CMAKE_BINARY_DIR}/tests/cosim/interrupted_compare TERM compare)
set_tests_properties(cosim_compare_interrupted_TERM PROPERTIES LABELS cosim TIMEOUT 180 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})

# Outputs that never lie: a full disk for the MPC record and the trace, a cut record, one run per folder.
add_test(NAME cosim_outputs_honest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_honest.sh $<TARGET_FILE:ecodrive> ${CMAKE_BINARY_DIR}/sumo_networks
                 ${CMAKE_BINARY_DIR}/tests/cosim/outputs_honest)
set_tests_properties(cosim_outputs_honest PROPERTIES LABELS cosim TIMEOUT 300 ENVIRONMENT SUMO_HOME=${ECO_SUMO_HOME})
