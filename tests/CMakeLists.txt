find_package(GTest REQUIRED)

# ThreadSanitizer finds data races, and these tests' code runs no second thread (the estimator,
# codecs, parsers, the golden replay): the tsan preset does not build them; ci and asan run them.
# Every test of daemon/, the SPSC ring's and the command-line ones stay under TSan.
set(orientd_single_thread_tests rate_filters_test predictor_test residual_model_test gyro_history_test kalman_filter_test quat_test
    calibration_test pair_fusion_test estimator_input_test gyro_noise_test evaluate_test trajectory_test
    output_codec_test dbc_decode_test dbc_second_reader_test can_bus_state_test tracker_protocol_test ads8688_test
    gpio_event_clock_test command_codec_test tracker_can_test housekeeping_codec_test csv_test config_test golden_test
    histogram_test cli_suggest_test)
find_package(Threads REQUIRED)
# One precompiled header for every test: GoogleTest, Eigen and the standard library were most
# of a test file's compile (parsing alone 7.7 of 13.6 s; with a precompiled header 9.3 s, measured
# on three test files). Built once, by this object library, with the tests' own flags.
option(ORIENTD_TEST_PCH "Compile the tests with one shared precompiled header" ON)
if(ORIENTD_TEST_PCH)
  add_library(orientd_test_pch OBJECT test_pch.cpp)
  target_link_libraries(orientd_test_pch PRIVATE Threads::Threads GTest::gtest Eigen3::Eigen orientd_warnings)
  target_compile_definitions(orientd_test_pch PRIVATE ORIENTD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_precompile_headers(orientd_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                            <algorithm> <array> <cmath> <cstdint> <memory> <optional> <string> <vector>)
endif()

# One executable per test file, named after it, linked with only the libraries it uses (LIBS),
# so a test that reaches past its layer does not link.
function(orientd_test name src)
  if(ORIENTD_SANITIZE STREQUAL "thread" AND name IN_LIST orientd_single_thread_tests)
    return()
  endif()
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE Threads::Threads GTest::gtest_main ${T_LIBS} orientd_warnings)
  target_compile_definitions(${name} PRIVATE ORIENTD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ORIENTD_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM orientd_test_pch)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endfunction()
function(orientd_tests libs)
  foreach(src ${ARGN})
    get_filename_component(name ${src} NAME)
    orientd_test(${name} ${src}.cpp LIBS ${libs})
  endforeach()
endfunction()

orientd_tests(orientd_pipeline pipeline/rate_filters_test pipeline/predictor_test pipeline/gyro_history_test
              pipeline/kalman_filter_test pipeline/spsc_ring_test)
# These draw their data with the simulator's random generator or scenarios.
orientd_tests(orientd_sim pipeline/quat_test pipeline/calibration_test pipeline/pair_fusion_test pipeline/estimator_input_test
              sim/gyro_noise_test sim/evaluate_test sim/trajectory_test sim/prediction_floor_test pipeline/residual_model_test)
orientd_tests(orientd_io io/output_codec_test io/dbc_decode_test io/dbc_second_reader_test io/can_bus_state_test
              io/tracker_protocol_test io/ads8688_test io/gpio_event_clock_test io/command_codec_test io/tracker_can_test
              io/housekeeping_codec_test io/csv_test)
orientd_tests(orientd_config config/config_test config/config_diff_test)
orientd_tests(orientd_daemon_rt daemon/clock_test)
orientd_tests(orientd_daemon_sources daemon/tracker_intake_test daemon/adc_timing_test daemon/serial_trackers_test
              daemon/sim_gyro_source_test)
orientd_tests(orientd_daemon_services daemon/state_file_test daemon/status_socket_test daemon/phase_table_test daemon/can_reopen_test
              daemon/wire_bytes_test)
orientd_tests(orientd_daemon_runtime daemon/output_cycle_test daemon/acquisition_cycle_test daemon/tracker_cycle_test)
# histogram_test also reads cyclictest's histogram through the latency command's parser.
orientd_tests(orientd_cli daemon/histogram_test daemon/cli_suggest_test)
orientd_tests(orientd_sim replay/golden_test)

# The accuracy suite (label accuracy): minutes of simulated flight per scenario. The sanitizer
# presets do not run it (scripts/test), so they do not build it either; nor does the arm64 preset
# by default (under emulation it runs on demand only: -DORIENTD_ACCURACY_TESTS=ON).
option(ORIENTD_ACCURACY_TESTS "Build the accuracy suite (label accuracy)" ON)
if(NOT ORIENTD_SANITIZE AND ORIENTD_ACCURACY_TESTS)
  orientd_tests(orientd_sim sim/paper_tables_test replay/accuracy_orbital_test replay/accuracy_slew_test replay/accuracy_gap_test
                replay/accuracy_bad_input_test replay/accuracy_kalman_test replay/lambda_startup_test replay/lambda_step_test
                replay/kalman_scale_test replay/tracker_slow_error_test)
  set_tests_properties(accuracy_orbital_test accuracy_slew_test accuracy_gap_test accuracy_bad_input_test accuracy_kalman_test
                       lambda_startup_test lambda_step_test kalman_scale_test tracker_slow_error_test paper_tables_test PROPERTIES LABELS accuracy TIMEOUT 1200)
endif()

# Real-time threads allocate nothing after start-up (62 s live run). The sanitizers interpose the
# allocator themselves, so this test exists only in plain builds.
if(NOT ORIENTD_SANITIZE)
  orientd_test(rt_alloc_test daemon/rt_alloc_test.cpp LIBS orientd_daemon)
  set_tests_properties(rt_alloc_test PROPERTIES TIMEOUT 300)
endif()

# The command-line tools as the script tests run them. In a cross build (preset arm64) each is a
# wrapper that runs the tool through the emulator (qemu-aarch64), as CTest does for the test
# executables themselves, so the same scripts test either architecture.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  foreach(tool orientd orientd-sim orientd-eval)
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/emulated/${tool}
         CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:${tool}> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(run_${tool} ${CMAKE_CURRENT_BINARY_DIR}/emulated/${tool})
  endforeach()
else()
  foreach(tool orientd orientd-sim orientd-eval)
    set(run_${tool} $<TARGET_FILE:${tool}>)
  endforeach()
endif()

# End-to-end through the installed command-line tools: sim → replay twice → byte-identical.
add_test(NAME replay_determinism_cli
  COMMAND ${CMAKE_COMMAND} -DSIM=${run_orientd-sim} -DORIENTD=${run_orientd}
          -DEVAL=${run_orientd-eval} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/determinism
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/determinism.cmake)

add_test(NAME replay_streaming_cli
  COMMAND ${CMAKE_COMMAND} -DSIM=${run_orientd-sim} -DORIENTD=${run_orientd}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/streaming -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/streaming.cmake)
# Streams 100 MB: a property of the code, not of the sanitizers, which would take minutes on it.
set_tests_properties(replay_streaming_cli PROPERTIES LABELS long TIMEOUT 600)

# The live daemon through its command line: frames, record → replay byte for byte, SIGTERM.
add_test(NAME live_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/live_cli_test.sh ${run_orientd}
         ${CMAKE_CURRENT_BINARY_DIR}/live_cli ${PROJECT_SOURCE_DIR})
set_tests_properties(live_cli_test PROPERTIES TIMEOUT 300)

# The reference board's device-tree overlay compiles and agrees with the hardware example config.
add_test(NAME board_overlay_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/board_overlay_test.sh ${PROJECT_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/board_overlay)

# daemon/'s layering, file and function sizes (tests/daemon/layout_test.sh says the rules).
add_test(NAME daemon_layout_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/layout_test.sh ${PROJECT_SOURCE_DIR})

# CTest starts the most expensive tests first using its cost data (Testing/Temporary/
# CTestCostData.txt), which a clean clone does not have; it would then start the longest tests
# wherever they come in the list and leave cores idle at the end. These costs are the seconds
# one Release run measured (2026-12-21, ctest -j5 on 2 cores); CTest replaces them with its own
# data once it has some.
set(long_tests live_cli_test 55 replay_streaming_cli 11 estimator_input_test 1 golden_test 1)
if(NOT ORIENTD_SANITIZE)
  list(APPEND long_tests rt_alloc_test 125 accuracy_kalman_test 112 accuracy_orbital_test 75 accuracy_gap_test 33
                         lambda_step_test 48 kalman_scale_test 17 tracker_slow_error_test 30 accuracy_bad_input_test 26 paper_tables_test 10 lambda_startup_test 9 accuracy_slew_test 6)
endif()
while(long_tests)
  list(POP_FRONT long_tests test_name test_cost)
  if(TEST ${test_name})  # not every tree has every test (the tsan preset's subset)
    set_tests_properties(${test_name} PROPERTIES COST ${test_cost})
  endif()
endwhile()

# Every command in README.md and docs/quickstart.md, as written, on this build tree (live runs
# shortened to 40 s). Not under the sanitizers: it runs the tools, which the other tests cover.
# Native builds only: the commands find the tools in the build tree by name.
if(NOT CMAKE_CROSSCOMPILING)
add_test(NAME docs_commands_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/commands_test.sh ${CMAKE_BINARY_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/docs_commands ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_commands_test PROPERTIES LABELS long TIMEOUT 900 COST 364)
endif()

# Tests that mostly wait on the clock (a live daemon for its set duration: the demo's 180 s, the
# allocation test's two minutes) leave a core idle for minutes. Every other test takes one slot of
# a "cores" resource, as many as this machine has (ctest-resources.json, which the test presets
# name), so a waiting test runs beside as many computing ones as there are cores, not in a
# core's place; `ctest -j` larger than the core count (scripts/test: cores + 3) lets it. Their
# daemons' threads run SCHED_FIFO (as root) and what they assert does not depend on timing to the
# millisecond. live_cli_test does (it fails on inputs past their cutoff), and under ASan a
# loaded machine made it fail once: it keeps a core.
set(orientd_waiting_tests docs_commands_test rt_alloc_test)
get_property(orientd_all_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS orientd_all_tests)
  if(NOT t IN_LIST orientd_waiting_tests)
    set_property(TEST ${t} PROPERTY RESOURCE_GROUPS cores:1)
  endif()
endforeach()
cmake_host_system_information(RESULT orientd_cores QUERY NUMBER_OF_LOGICAL_CORES)
set(orientd_core_list "")
foreach(i RANGE 1 ${orientd_cores})
  list(APPEND orientd_core_list "{\"id\": \"${i}\", \"slots\": 1}")
endforeach()
list(JOIN orientd_core_list ", " orientd_core_list)
file(WRITE ${CMAKE_BINARY_DIR}/ctest-resources.json
     "{\"version\": {\"major\": 1, \"minor\": 0}, \"local\": [{\"cores\": [${orientd_core_list}]}]}\n")
