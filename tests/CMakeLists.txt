find_package(GTest REQUIRED)

function(orientd_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main orientd_sim orientd_io orientd_config orientd_daemon orientd_warnings)
  target_compile_definitions(${name} PRIVATE ORIENTD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

orientd_test(quat_test pipeline/quat_test.cpp)
orientd_test(rate_filters_test pipeline/rate_filters_test.cpp)
orientd_test(pair_fusion_test pipeline/pair_fusion_test.cpp)
orientd_test(predictor_test pipeline/predictor_test.cpp)
orientd_test(calibration_test pipeline/calibration_test.cpp)
orientd_test(gyro_history_test pipeline/gyro_history_test.cpp)
orientd_test(estimator_input_test pipeline/estimator_input_test.cpp)
orientd_test(gyro_noise_test sim/gyro_noise_test.cpp)
orientd_test(csv_test io/csv_test.cpp)
orientd_test(config_test config/config_test.cpp)
orientd_test(accuracy_test replay/accuracy_test.cpp)
orientd_test(golden_test replay/golden_test.cpp)
set_tests_properties(accuracy_test PROPERTIES LABELS accuracy TIMEOUT 1200)

# End-to-end through the installed command-line tools: sim → replay twice → byte-identical.
add_test(NAME replay_determinism_cli
  COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:orientd-sim> -DORIENTD=$<TARGET_FILE:orientd>
          -DEVAL=$<TARGET_FILE:orientd-eval> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/determinism
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay/determinism.cmake)
