# libFuzzer targets (clang, -DECO_ENABLE_FUZZ=ON: the asan preset) for the readers of user files. Label fuzz:
# each runs 15 s from its seed corpus (tests/fuzz/corpus/<name>/), about 75 s in all; a longer run by hand:
#   build/asan/tests/fuzz/fuzz_cycle_csv -max_total_time=600 -rss_limit_mb=2048 NEW_DIR tests/fuzz/corpus/cycle_csv
# fuzz_sumocfg (the user-scenario reader) and fuzz_spat_feed (the SPaT feed reader) need eco_cosim_core, built when SUMO is found; NAME.dict, where there is
# one, is the target's libFuzzer dictionary.
set(ECO_FUZZ_TARGETS cycle_csv vehicle_ini mpc_record)
if(TARGET eco_cosim_core)
  list(APPEND ECO_FUZZ_TARGETS sumocfg spat_feed)
endif()
foreach(name ${ECO_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE eco_controller)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  set(dict "")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict "-dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict")
  endif()
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -E env TMPDIR=${CMAKE_CURRENT_BINARY_DIR}
                   bash -c "mkdir -p '${work}' && exec '$<TARGET_FILE:fuzz_${name}>' -max_total_time=15 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 ${dict} '${work}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}'")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
if(TARGET fuzz_sumocfg)
  find_package(pugixml REQUIRED)
  target_link_libraries(fuzz_sumocfg PRIVATE eco_cosim_core pugixml::pugixml)
endif()
if(TARGET fuzz_spat_feed)
  target_link_libraries(fuzz_spat_feed PRIVATE eco_cosim_core)
endif()
