plv_add_test(test_health SOURCES test_registry.cpp test_stream_checks.cpp test_image_monitor.cpp test_calibration.cpp
             test_health_monitor.cpp test_gyro_vision.cpp test_fuzz.cpp LIBS plv::health plv::sim_core)
plv_add_test(test_health_euroc SOURCES test_euroc_streams.cpp LIBS plv::health)
target_compile_definitions(test_health_euroc PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
plv_add_test(test_health_no_alloc SOURCES test_no_alloc.cpp LIBS plv::health plv::alloc_counter)
# The image checks on the real clips' frames, decoded by the EuRoC driver's PNG decoder.
if(TARGET plv_drivers_euroc)
  plv_add_test(test_health_euroc_images SOURCES test_euroc_images.cpp LIBS plv::health plv::drivers_euroc)
  target_compile_definitions(test_health_euroc_images PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
endif()
