# platform/: lock-free structures, fixed-rate loop, histograms, real-time setup (docs/platform.md).
plv_add_test(test_platform_concurrency SOURCES test_spsc_ring.cpp test_latest_value.cpp test_buffer_pool.cpp
             test_wakeup.cpp
             LIBS plv::platform TIMEOUT 120 LABELS threads)
plv_add_test(test_platform_timing SOURCES test_histogram.cpp test_fixed_rate_loop.cpp test_loop_early_wake.cpp test_jitter.cpp
             LIBS plv::platform TIMEOUT 120 LABELS threads)
plv_add_test(test_platform_rt SOURCES test_rt_setup.cpp test_thread.cpp LIBS plv::platform TIMEOUT 120)
plv_add_test(test_platform_no_alloc SOURCES test_no_alloc.cpp LIBS plv::platform plv::alloc_counter TIMEOUT 120)
# RESOURCE_LOCK both_cores (plv_add_test): the paced live-policy tests (PacedLiveDropNewestEqualsSequential,
# the slow front end's counted drops) need the two cores they were designed for; beside the QEMU guest test
# a fresh clone's CI dropped 26 frames at 25x real time.
plv_add_test(test_platform_pipeline SOURCES test_pipeline.cpp test_pipeline_late_camera.cpp LIBS plv::platform TIMEOUT 120
             LABELS threads RESOURCE_LOCK both_cores)
plv_add_test(test_platform_clock_sync SOURCES test_clock_sync.cpp LIBS plv::platform TIMEOUT 120)
