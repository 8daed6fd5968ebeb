# The daemon, one library per folder, each linking only the folders below it, so the linker keeps
# the layering: rt (rings, wire types, counters, clocks, thread set-up) < sources (trigger, rate
# sensors, trackers, sinks) < services (CAN inputs and telemetry, status socket, sd_notify, state
# file) < runtime (the threads' cycles, the wiring, the supervisor, start and stop) < cli (main
# and one file per sub-command). Each folder's README.md says what lives there.
find_package(Threads REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(orientd_daemon_rt STATIC rt/histogram.cpp rt/rt_setup.cpp)
target_include_directories(orientd_daemon_rt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_daemon_rt PUBLIC orientd_pipeline Threads::Threads PRIVATE orientd_warnings)

add_library(orientd_daemon_sources STATIC
  sources/sim_sources.cpp sources/gpio_trigger.cpp sources/serial_trackers.cpp sources/tracker_intake.cpp
  sources/can_trackers.cpp sources/output_sinks.cpp)
target_link_libraries(orientd_daemon_sources PUBLIC orientd_daemon_rt orientd_io orientd_config orientd_sim PRIVATE orientd_warnings)

add_library(orientd_daemon_services STATIC
  services/can_inputs.cpp services/can_housekeeping.cpp services/status_socket.cpp services/sd_notify.cpp
  services/state_file.cpp services/instance_lock.cpp services/counters_text.cpp services/phase_table.cpp)
target_link_libraries(orientd_daemon_services PUBLIC orientd_daemon_sources PRIVATE PkgConfig::LIBSYSTEMD orientd_warnings)

add_library(orientd_daemon_runtime STATIC
  runtime/acquisition_cycle.cpp runtime/tracker_cycle.cpp runtime/output_cycle.cpp runtime/wiring.cpp
  runtime/supervisor.cpp runtime/run_monitor.cpp runtime/recorder.cpp runtime/live_error.cpp
  runtime/health_monitor.cpp runtime/calibration_saver.cpp runtime/status_report.cpp runtime/runtime.cpp runtime/run_signals.cpp
  runtime/config_reload.cpp runtime/estimator_setup.cpp)
target_link_libraries(orientd_daemon_runtime PUBLIC orientd_daemon_services PRIVATE orientd_warnings)

add_library(orientd_cli STATIC
  cli/run_command.cpp cli/replay_command.cpp cli/latency_command.cpp cli/feed_command.cpp
  cli/can_decode_command.cpp cli/cli_suggest.cpp cli/can_capture.cpp cli/can_command.cpp cli/config_commands.cpp cli/status_command.cpp
  cli/seconds_check.cpp)
target_link_libraries(orientd_cli PUBLIC orientd_daemon_runtime CLI11::CLI11 PRIVATE orientd_warnings)

# Everything above, for the tests and benchmarks that drive the daemon as a whole.
add_library(orientd_daemon INTERFACE)
target_link_libraries(orientd_daemon INTERFACE orientd_cli)

add_executable(orientd cli/main.cpp)
target_link_libraries(orientd PRIVATE orientd_cli CLI11::CLI11 orientd_warnings)
target_compile_definitions(orientd PRIVATE ORIENTD_VERSION="${PROJECT_VERSION}")
install(TARGETS orientd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
