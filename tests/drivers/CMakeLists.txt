# drivers/: protocol decoders (fuzz-style), driver logic against fakes and device models. The *_kernel
# tests need the real kernel's devices (vcan, vivid, spidev): on the host they skip themselves; the
# QEMU target (qemu/) runs them inside a guest.
plv_add_test(test_drivers_can SOURCES test_can_imu_protocol.cpp test_can_imu_source.cpp
             LIBS plv::can_imu TIMEOUT 120)

# Kernel tests in a QEMU guest (x86_64 host, non-sanitizer builds): one static test binary, compiled
# for the baseline x86-64 ISA (the guest CPU is QEMU's TCG model, without AVX-512), with the driver
# sources compiled in rather than linked from the -march=native libraries.
if(NOT CMAKE_CROSSCOMPILING AND NOT PLV_SANITIZE AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_drv ${PROJECT_SOURCE_DIR}/drivers)
  add_executable(test_drivers_kernel
    kernel/test_can_kernel.cpp kernel/test_spi_kernel.cpp kernel/test_v4l2_kernel.cpp
    ${_drv}/v4l2/src/frame_convert.cpp ${_drv}/v4l2/src/v4l2_camera.cpp
    ${_drv}/can/src/can_imu_protocol.cpp ${_drv}/can/src/can_imu_source.cpp ${_drv}/can/src/can_sender.cpp
    ${_drv}/spi/src/adis16448.cpp ${_drv}/spi/src/spidev_transport.cpp
    ${PROJECT_SOURCE_DIR}/platform/src/clock_sync.cpp ${PROJECT_SOURCE_DIR}/platform/src/fixed_rate_loop.cpp)
  plv_set_warnings(test_drivers_kernel)
  target_include_directories(test_drivers_kernel PRIVATE
    ${_drv}/can/include ${_drv}/spi/include ${_drv}/v4l2/include ${_drv}/common/include ${PROJECT_SOURCE_DIR}/platform/include)
  target_compile_options(test_drivers_kernel PRIVATE -march=x86-64 -mtune=generic)
  target_link_libraries(test_drivers_kernel PRIVATE GTest::gtest GTest::gtest_main)
  target_link_options(test_drivers_kernel PRIVATE -static)
  add_test(NAME drivers_qemu_x86_64
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/qemu/run_qemu.sh x86_64 ${CMAKE_BINARY_DIR}/qemu-x86_64
                   $<TARGET_FILE:test_drivers_kernel>)
  set_tests_properties(drivers_qemu_x86_64 PROPERTIES LABELS qemu SKIP_RETURN_CODE 77 TIMEOUT 240)
endif()
plv_add_test(test_drivers_adis16448 SOURCES test_adis16448.cpp adis16448_model.cpp LIBS plv::spi_imu TIMEOUT 120)
plv_add_test(test_drivers_v4l2 SOURCES test_v4l2.cpp LIBS plv::v4l2_camera TIMEOUT 120)
