# Simulator unit tests (no filter) and a small end-to-end study with PLV's filter.
plv_add_test(test_sim
  SOURCES test_rng.cpp test_trajectory.cpp test_imu_sim.cpp test_camera.cpp test_scenario.cpp test_metrics.cpp test_lines.cpp
  LIBS plv_sim_core)
# The runner's threading with a stand-in filter: the ThreadSanitizer preset runs this one (label
# threads) and does not compile the filter; test_sim_study runs the real filter in the other presets.
plv_add_test(test_sim_runner SOURCES test_monte_carlo_runner.cpp LIBS plv_sim_core LABELS threads)
plv_add_test(test_sim_study SOURCES test_study.cpp LIBS plv_sim_study)
# The Monte-Carlo consistency study skips itself under sanitizers and emulation (a statistic of the
# algorithm, minutes there); it is not even compiled in those presets, to save CI build time.
if(NOT PLV_SANITIZE AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
  plv_add_test(test_sim_consistency SOURCES test_consistency.cpp LIBS plv_sim_study TIMEOUT 1500)
endif()
