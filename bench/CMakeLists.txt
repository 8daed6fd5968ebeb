# Reproduction of the paper's results and performance benchmarks (not run by ctest).
foreach(b reproduce replay_speed fit_gyro_noise compare_estimators prediction_floor)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE orientd_sim CLI11::CLI11 orientd_warnings)
endforeach()

# The ring benchmark against Boost's SPSC queue (header-only Boost; Google Benchmark).
find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_executable(ring_bench ring_bench.cpp)
target_link_libraries(ring_bench PRIVATE orientd_pipeline benchmark::benchmark Boost::headers Threads::Threads orientd_warnings)
