# Truth and sensor simulator (library + orientd-sim).
add_library(orientd_sim STATIC gyro_noise.cpp trajectory.cpp scenario.cpp evaluate.cpp consistency.cpp run.cpp pooled.cpp fusion_study.cpp paper_tables.cpp
            prediction_floor.cpp)
target_include_directories(orientd_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_sim PUBLIC orientd_pipeline orientd_io orientd_config PRIVATE orientd_warnings)

add_executable(orientd-sim sim_main.cpp)
target_link_libraries(orientd-sim PRIVATE orientd_sim orientd_io orientd_config CLI11::CLI11 orientd_warnings)
target_compile_definitions(orientd-sim PRIVATE ORIENTD_VERSION="${PROJECT_VERSION}")
install(TARGETS orientd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(orientd-eval eval_main.cpp)
target_link_libraries(orientd-eval PRIVATE orientd_sim orientd_io CLI11::CLI11 orientd_warnings)
target_compile_definitions(orientd-eval PRIVATE ORIENTD_VERSION="${PROJECT_VERSION}")
install(TARGETS orientd-eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
