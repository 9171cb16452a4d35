# CLI checks of `ecodrive cycle` (label cli), run through cli_check.sh: a good run writes its complete output
# set; bad input gives a clear error and leaves no output set behind.
set(check ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.sh)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ini ${CMAKE_SOURCE_DIR}/config/vehicle.ini)

function(eco_cli_test name mode dir)
  add_test(NAME ${name} COMMAND bash ${check} ${mode} $<TARGET_FILE:ecodrive> ${work}/${dir} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()

eco_cli_test(cli_cycle_ftp75_outputs outputs ftp75 ftp75)
eco_cli_test(cli_missing_cycle_file fails missing "/nonexistent/cycle.csv: no such file"
             --cycle /nonexistent/cycle.csv)
eco_cli_test(cli_malformed_cycle_file bad-cycle malformed "time_s,speed_mps\\n0,0\\n1,abc\\n"
             "bad_cycle.csv:3: field 'speed_mps' = 'abc' is not a finite number")
eco_cli_test(cli_cycle_time_not_increasing bad-cycle time "time_s,speed_mps\\n0,0\\n1,1\\n1,2\\n"
             "bad_cycle.csv:4: time_s = 1")
eco_cli_test(cli_unknown_ini_key bad-ini unknown ${ini} "s/^mass_kg = /mass_lbs = /"
             "unknown key 'body.mass_lbs'")
eco_cli_test(cli_negative_mass bad-ini mass ${ini} "s/^mass_kg = .*/mass_kg = -1814.37/"
             "body.mass_kg = -1814.37: expected")
eco_cli_test(cli_soc_window_reversed bad-ini soc ${ini} "s/^soc_max = .*/soc_max = 0.20/"
             "battery.soc_min = 0.3: expected 0 <= soc_min < soc_max (SoC window not reversed)")
eco_cli_test(cli_unknown_option untouched option 1 "unrecognised option '--bogus'"
             --cycle ftp75 --bogus)
eco_cli_test(cli_soak_temp_not_a_number untouched soak 1
             "--soak-temp-c hot: expected 'warm' or a temperature in [-30, 50] degC" --cycle ftp75 --soak-temp-c hot)
eco_cli_test(cli_thermal_kv_reversed bad-ini kv ${ini} "s/^oil_kv40_cst = .*/oil_kv40_cst = 5/"
             "thermal.oil_kv40_cst = 5: expected oil_kv100_cst (> 1) < value < 1000 cSt")

# The installed binary runs from another folder with only the installed files (README command 1 installs).
add_test(NAME cli_installed_layout
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install)
set_tests_properties(cli_installed_layout PROPERTIES LABELS cli)

eco_cli_test(cli_help_keeps_outputs untouched help 0 "ecodrive cycle options" --help)
eco_cli_test(cli_soc_start_nan fails soc_nan "--soc-start nan: expected a finite value in [0.3, 0.8]"
             --cycle hwfet --soc-start nan)
eco_cli_test(cli_soc_start_negative fails soc_neg "--soc-start -0.3: expected a finite value in [0.3, 0.8]"
             --cycle hwfet --soc-start -0.3)
eco_cli_test(cli_cycle_directory fails cycle_dir "/: is a directory, expected a CSV table" --cycle /)
eco_cli_test(cli_cycle_dev_zero fails cycle_zero "/dev/zero: not a regular file" --cycle /dev/zero)
eco_cli_test(cli_config_directory fails config_dir "/: is a directory, expected a vehicle parameter file"
             --cycle hwfet --config /)
eco_cli_test(cli_map_speed_max_huge bad-ini map_speed ${ini} "s/^map_speed_max_rpm = .*/map_speed_max_rpm = 1e30/"
             "engine.map_speed_max_rpm = 1e+30: expected max_speed_rpm <= value <= 1.5 x max_speed_rpm")
eco_cli_test(cli_battery_temperature_nan bad-ini temp_nan ${ini} "s/^temperature_c = .*/temperature_c = nan/"
             "battery.temperature_c = nan: expected -40 <= value <= 80 degC")
eco_cli_test(cli_source_displacement_inf bad-ini disp_inf ${ini}
             "s/^source_displacement_l = .*/source_displacement_l = inf/"
             "engine.source_displacement_l = inf: expected 0.5 <= value <= 8 L")
# A value holding Boost's own placeholder: its error text used to be expanded without end (params/option_error.hpp).
eco_cli_test(cli_soc_start_placeholder untouched soc_placeholder 1
             "the argument ('%25value%25') for option '--soc-start' is invalid" --cycle hwfet --soc-start %value%)
eco_cli_test(cli_ini_value_placeholder bad-ini ini_placeholder ${ini} "s/^road_load_a_n = .*/road_load_a_n = %value%/"
             "the argument ('%25value%25') for option 'body.road_load_a_n' is invalid")

# Hostile options to run and compare: one error naming the option, the value and the range, before anything
# is written (reject_check.sh).
if(ECO_HAS_SUMO)
  set(reject ${CMAKE_CURRENT_SOURCE_DIR}/reject_check.sh)
  function(eco_reject name mode expected)
    add_test(NAME ${name} COMMAND bash ${reject} $<TARGET_FILE:ecodrive> ${work}/${name} ${mode} ${expected} ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 60 ENVIRONMENT SUMO_HOME=/usr/share/sumo)
  endfunction()
  set(run run --corridor smoke --quiet --out @OUT@)
  eco_reject(cli_run_gamma_nan untouched "--gamma nan: expected a finite value in [0, 1]" ${run} --gamma nan)
  eco_reject(cli_run_gamma_negative untouched "--gamma -3: expected a finite value in [0, 1]" ${run} --gamma -3)
  eco_reject(cli_run_accel_max_nan untouched "--accel-max nan: expected a finite value in (0, 2.5]"
             ${run} --accel-max nan)
  eco_reject(cli_run_accel_max_negative untouched "--accel-max -2: expected a finite value in (0, 2.5]"
             ${run} --accel-max -2)
  eco_reject(cli_run_tf_inf untouched "--tf inf: expected a finite value in [1, 3600] s" ${run} --tf inf)
  eco_reject(cli_run_max_drive_nan untouched "--max-drive-s nan: expected a finite value in (0, 86400] s"
             ${run} --max-drive-s nan)
  eco_reject(cli_run_corridor_margin_inf untouched "--corridor-margin inf: expected a finite value in [0, 60] s"
             ${run} --corridor-margin inf)
  eco_reject(cli_run_dd_tiny untouched "--dd 1e-09: expected a finite value in [0.5, 100] m" ${run} --dd 1e-9)
  eco_reject(cli_run_grid_huge untouched "--grid 500,500,500,50,50: 1.25e+08 states per horizon layer"
             ${run} --grid 500,500,500,50,50)
  eco_reject(cli_run_lookahead_huge untouched "--lookahead-steps 100000: expected an integer in [0, 2000]"
             ${run} --corridor-dp off --lookahead-steps 100000 --lookahead-tf 1e6)
  eco_reject(cli_run_warmup_huge untouched "--warmup-s 1e+09: expected a finite value in [0, 86400] s"
             ${run} --warmup-s 1e9)
  eco_reject(cli_run_sumo_timeout_zero untouched "--sumo-timeout 0: expected a finite value in (0, 3600] s"
             ${run} --sumo-timeout 0)
  eco_reject(cli_run_ego_route_blank untouched "--ego-route ' ': no edges given" ${run} --ego-route " ")
  eco_reject(cli_run_controller_path untouched "--controller ../../x: expected baseline, glosa, eco-approach, dp-mpc or oracle"
             ${run} --controller ../../x)
  eco_reject(cli_compare_gamma_nan untouched "--gamma nan: expected a finite value in [0, 1]"
             compare --corridor smoke --quiet --out @OUT@ --gamma nan)
  eco_reject(cli_run_corridor_directory stale-gone "--corridor @OUT@: is a directory"
             run --corridor @OUT@ --quiet --out @OUT@)
  eco_reject(cli_run_config_directory stale-gone "@OUT@: is a directory, expected a vehicle parameter file"
             ${run} --config @OUT@)
  eco_reject(cli_run_config_dev_zero stale-gone "/dev/zero: not a regular file" ${run} --config /dev/zero)
  eco_reject(cli_replay_record_directory untouched "@OUT@: not a regular file" mpc-replay --record @OUT@)
endif()
