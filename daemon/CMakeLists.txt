# The daemon: command line, live runtime (threads, rings, sources, housekeeping), replay and
# latency commands. Links the simulator for the built-in simulated sensors.
find_package(Threads REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(orientd_daemon STATIC
  replay_command.cpp counters_text.cpp
  rt_setup.cpp histogram.cpp sim_sources.cpp gpio_trigger.cpp serial_trackers.cpp tracker_intake.cpp can_trackers.cpp can_inputs.cpp can_housekeeping.cpp feed_command.cpp housekeeping.cpp runtime.cpp
  run_command.cpp latency_command.cpp state_file.cpp instance_lock.cpp sd_notify.cpp status_socket.cpp can_decode_command.cpp cli_suggest.cpp phase_table.cpp)
target_include_directories(orientd_daemon PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_daemon PUBLIC orientd_pipeline orientd_io orientd_config orientd_sim Threads::Threads CLI11::CLI11
  PRIVATE PkgConfig::LIBSYSTEMD orientd_warnings)

add_executable(orientd main.cpp)
target_link_libraries(orientd PRIVATE orientd_daemon CLI11::CLI11 orientd_warnings)
install(TARGETS orientd RUNTIME DESTINATION bin)
