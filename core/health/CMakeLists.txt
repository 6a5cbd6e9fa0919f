# plv::health (docs/health.md): findings registry, stream, image and calibration checks, and the health
# state of every output pose. Eigen and the estimator's basic types only: no engine, front end, OpenCV or
# drivers, so replay, plv_latency and plv_live share it.
add_library(plv_health STATIC
  src/finding.cpp
  src/registry.cpp
  src/report.cpp
  src/stamp_monitor.cpp
  src/imu_monitor.cpp
  src/coverage.cpp
  src/stream_checks.cpp
  src/image_monitor.cpp
  src/gyro_vision.cpp
  src/calibration_checks.cpp
  src/health_monitor.cpp
)
add_library(plv::health ALIAS plv_health)
target_include_directories(plv_health PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_health PUBLIC plv::estimator Eigen3::Eigen)
plv_set_warnings(plv_health)
