# Trajectory evaluation (Eigen only): TUM trajectories, association with a ground truth, SE3 and
# 4-DoF (position + yaw) alignment, ATE and RPE. Used by plv_eval / plv_replay and their tests.
add_library(plv_eval STATIC
  src/trajectory.cpp
  src/tum_io.cpp
  src/alignment.cpp
  src/metrics.cpp
)
add_library(plv::eval ALIAS plv_eval)
target_include_directories(plv_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_eval PUBLIC plv::estimator Eigen3::Eigen)
plv_set_warnings(plv_eval)
