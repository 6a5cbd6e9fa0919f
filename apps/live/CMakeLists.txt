# plv_live: V4L2 camera + CAN or SPI IMU from a YAML file (docs/drivers.md, "plv_live").
# plv_live_lib (configuration, sources, ASL recorder, --record-only) has no OpenCV: PNGs are written by
# png_writer (stored deflate), so the record-only program also links statically for the QEMU end-to-end
# test (tests/drivers/CMakeLists.txt, plv_live_guest).
add_library(plv_live_lib STATIC live_config.cpp live_sources.cpp record_only.cpp asl_recorder.cpp png_writer.cpp)
target_include_directories(plv_live_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_live_lib PUBLIC plv::v4l2_camera plv::can_imu plv::spi_imu PRIVATE plv::yaml)
plv_set_warnings(plv_live_lib)
if(NOT PLV_APPS_LIBRARIES_ONLY)  # the libraries only, for the tests (apps/CMakeLists.txt)
  add_executable(plv_live plv_live.cpp)
  target_link_libraries(plv_live PRIVATE plv_live_lib plv::cli)
  plv_set_warnings(plv_live)
  set_target_properties(plv_live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
endif()
# The estimator mode: the live sources through platform::Pipeline with the VIO engine of core/vio
# (apps/common's plv_app_engine gives the calibration loading and the init summary, plv_app_rt the RT setup
# and the latency report). Built wherever the engine is, aarch64 included (no replay sources, no PNG
# decoding). Without it plv_live is record-only.
if(TARGET plv_app_engine)
  add_library(plv_live_vio STATIC live_vio.cpp)
  target_link_libraries(plv_live_vio PUBLIC plv_live_lib plv_app_engine plv_app_rt plv::vio)
  plv_set_warnings(plv_live_vio)
  if(TARGET plv_live)
    target_link_libraries(plv_live PRIVATE plv_live_vio)
    target_compile_definitions(plv_live PRIVATE PLV_LIVE_HAVE_ESTIMATOR=1)
  endif()
else()
  message(STATUS "apps/live: plv_app_engine (the VIO engine) not built, plv_live is record-only")
endif()
