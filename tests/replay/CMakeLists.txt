# The replay (apps/common's plv_app_replay over the VIO engine of core/vio) on the real EuRoC clips; skips
# when they are absent.
if(NOT TARGET plv_app_replay)
  return()
endif()
plv_add_test(test_replay SOURCES test_replay.cpp LIBS plv_app_replay)
target_compile_definitions(test_replay PRIVATE PLV_EUROC_DIR="${CMAKE_SOURCE_DIR}/../shared/data/euroc")
# The threaded runtime with the real engine against run_sequential; counts estimator-thread allocations.
plv_add_test(test_vio_pipeline SOURCES test_vio_pipeline.cpp LIBS plv_app_replay plv::alloc_counter TIMEOUT 300
             LABELS threads)
target_compile_definitions(test_vio_pipeline PRIVATE PLV_EUROC_DIR="${CMAKE_SOURCE_DIR}/../shared/data/euroc")
if(TARGET plv_render_core)
  plv_add_test(test_replay_rendered SOURCES test_rendered.cpp LIBS plv_app_replay plv::render)
endif()
