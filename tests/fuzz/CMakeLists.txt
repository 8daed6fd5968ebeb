# libFuzzer targets (clang only; configured by scripts/fuzz with -DORIENTD_FUZZ=ON).
foreach(t config_fuzz state_fuzz can_fuzz tracker_fuzz)
  add_executable(${t} ${t}.cpp)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(config_fuzz PRIVATE orientd_config)
target_link_libraries(state_fuzz PRIVATE orientd_daemon)
target_link_libraries(can_fuzz PRIVATE orientd_io)
target_link_libraries(tracker_fuzz PRIVATE orientd_io)
