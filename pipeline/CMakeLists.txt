# The estimation core: pure stages, no threads, sockets or clocks. Links Eigen only.
add_library(orientd_pipeline STATIC
  quat.cpp
  rate_filters.cpp
  rate_sensors.cpp
  gyro_history.cpp
  lambda_estimator.cpp
  pair_fusion.cpp
  calibration.cpp
  predictor.cpp
  polyfit.cpp
  residual_model.cpp
  joint_estimator.cpp
  kalman_filter.cpp
  kalman_estimator.cpp
  estimator.cpp
)
target_include_directories(orientd_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_pipeline PUBLIC Eigen3::Eigen PRIVATE orientd_warnings)
