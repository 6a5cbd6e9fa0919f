# plv_live: V4L2 camera + CAN or SPI IMU from a YAML file, recording an ASL folder (docs/drivers.md).
# No OpenCV: PNGs are written by png_writer (stored deflate), so the program also links statically
# for the QEMU end-to-end test.
add_library(plv_live_lib STATIC live_config.cpp asl_recorder.cpp png_writer.cpp)
target_include_directories(plv_live_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_live_lib PUBLIC plv::v4l2_camera plv::can_imu plv::spi_imu)
plv_set_warnings(plv_live_lib)
add_executable(plv_live plv_live.cpp)
target_link_libraries(plv_live PRIVATE plv_live_lib)
plv_set_warnings(plv_live)
set_target_properties(plv_live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
