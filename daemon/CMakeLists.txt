# The daemon: command line, replay command (live runtime: issue 3).
add_library(orientd_daemon STATIC replay_command.cpp counters_text.cpp)
target_include_directories(orientd_daemon PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_daemon PUBLIC orientd_pipeline orientd_io orientd_config PRIVATE orientd_warnings)

add_executable(orientd main.cpp)
target_link_libraries(orientd PRIVATE orientd_daemon CLI11::CLI11 orientd_warnings)
install(TARGETS orientd RUNTIME DESTINATION bin)
