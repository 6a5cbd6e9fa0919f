# The measurement-level simulator (Eigen only) and the Monte-Carlo consistency study.
#   plv_sim_core:  trajectory, landmarks, camera, IMU, initial state, RNG, metrics, study runner.
#                  Uses only the estimator's basic headers (types, so3, state, imu, config).
#   plv_sim_study: run_study() with plv::Filter (filter_study.cpp is the only file that includes
#                  the filter).
add_library(plv_sim_core STATIC
  src/rng.cpp
  src/trajectory.cpp
  src/landmarks.cpp
  src/line_landmarks.cpp
  src/camera.cpp
  src/imu_sim.cpp
  src/initial_state.cpp
  src/scenario.cpp
  src/pose_metrics.cpp
  src/monte_carlo.cpp
)
add_library(plv::sim_core ALIAS plv_sim_core)
target_include_directories(plv_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_sim_core PUBLIC plv::estimator plv::vio_config Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(plv_sim_core PUBLIC Threads::Threads)
# No fused multiply-add contraction: the random streams (and as much of the simulation as libm allows)
# are then bit-identical on x86-64 and aarch64.
target_compile_options(plv_sim_core PRIVATE -ffp-contract=off)
plv_set_warnings(plv_sim_core)

add_library(plv_sim_study STATIC src/filter_study.cpp)
add_library(plv::sim_study ALIAS plv_sim_study)
target_link_libraries(plv_sim_study PUBLIC plv_sim_core plv::filter)
plv_set_warnings(plv_sim_study)
