# Simulator unit tests (no filter) and a small end-to-end study with PLV's filter.
plv_add_test(test_sim
  SOURCES test_rng.cpp test_trajectory.cpp test_imu_sim.cpp test_camera.cpp test_scenario.cpp test_metrics.cpp test_lines.cpp
  LIBS plv_sim_core)
plv_add_test(test_sim_study SOURCES test_study.cpp LIBS plv_sim_study LABELS threads)
plv_add_test(test_sim_consistency SOURCES test_consistency.cpp LIBS plv_sim_study TIMEOUT 1500)
