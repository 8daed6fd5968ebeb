# Reproduction of the paper's results and performance benchmarks (not run by ctest).
foreach(b reproduce replay_speed fit_gyro_noise)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE orientd_sim CLI11::CLI11 orientd_warnings)
endforeach()
