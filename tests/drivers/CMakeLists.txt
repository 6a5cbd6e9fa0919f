# drivers/: protocol decoders (fuzz-style), driver logic against fakes and device models. The *_kernel
# tests need the real kernel's devices (vcan, vivid, spidev): on the host they skip themselves; the
# QEMU target (qemu/) runs them inside a guest.
plv_add_test(test_drivers_can SOURCES test_can_imu_protocol.cpp test_can_imu_source.cpp
             LIBS plv::can_imu TIMEOUT 120)
plv_add_test(test_drivers_adis16448 SOURCES test_adis16448.cpp adis16448_model.cpp LIBS plv::spi_imu TIMEOUT 120)
plv_add_test(test_drivers_v4l2 SOURCES test_v4l2.cpp LIBS plv::v4l2_camera TIMEOUT 120)
plv_add_test(test_drivers_no_alloc SOURCES test_no_alloc.cpp adis16448_model.cpp
             LIBS plv::can_imu plv::spi_imu plv::alloc_counter TIMEOUT 120)

# Kernel tests in a QEMU guest (non-sanitizer builds; x86_64 natively, aarch64 in the cross build):
# one static test binary with the driver sources compiled in (not linked from the -march=native
# libraries: the x86_64 TCG guest CPU has no AVX-512, so that binary targets baseline x86-64).
set(_plv_qemu_arch "")
if(NOT PLV_SANITIZE)
  if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    set(_plv_qemu_arch x86_64)
  elseif(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(_plv_qemu_arch aarch64)
  endif()
endif()
if(_plv_qemu_arch)
  set(_drv ${PROJECT_SOURCE_DIR}/drivers)
  add_executable(test_drivers_kernel
    kernel/test_can_kernel.cpp kernel/test_spi_kernel.cpp kernel/test_v4l2_kernel.cpp
    ${_drv}/v4l2/src/frame_convert.cpp ${_drv}/v4l2/src/v4l2_camera.cpp
    ${_drv}/can/src/can_imu_protocol.cpp ${_drv}/can/src/can_imu_source.cpp ${_drv}/can/src/can_sender.cpp
    ${_drv}/spi/src/adis16448.cpp ${_drv}/spi/src/spidev_transport.cpp
    ${PROJECT_SOURCE_DIR}/platform/src/clock_sync.cpp ${PROJECT_SOURCE_DIR}/platform/src/fixed_rate_loop.cpp
    ${PROJECT_SOURCE_DIR}/platform/src/wakeup.cpp)
  plv_set_warnings(test_drivers_kernel)
  target_include_directories(test_drivers_kernel PRIVATE
    ${_drv}/can/include ${_drv}/spi/include ${_drv}/v4l2/include ${_drv}/common/include
    ${PROJECT_SOURCE_DIR}/platform/include)
  if(_plv_qemu_arch STREQUAL x86_64)
    target_compile_options(test_drivers_kernel PRIVATE -march=x86-64 -mtune=generic)
  endif()
  # plv::time: header-only (plv/time.hpp, which the platform's headers include), no flags of its own.
  target_link_libraries(test_drivers_kernel PRIVATE plv::time GTest::gtest GTest::gtest_main)
  target_link_options(test_drivers_kernel PRIVATE -static)
  # plv_live and plv_can_imu_sender for the end-to-end script (qemu/e2e_live.sh).
  # aarch64: the cross build's own plv_live (apps/live, the program the bundle installs) with the
  # estimator, dynamically linked: run_qemu.sh puts the loader and the libraries it needs (readelf -d
  # NEEDED, recursively, from the --libdir folders: the cross toolchain's glibc and libstdc++, then the
  # Debian arm64 multiarch folder with OpenCV core/imgproc/video/..., yaml-cpp) into the guest, and
  # e2e_live.sh runs it at rest on vivid + vcan (qemu/vivid_cam0.yaml, qemu/static_imu0.yaml). Nothing
  # is compiled again for the guest. Without the apps (PLV_BUILD_APPS=OFF) or the engine it falls back
  # to the record-only plv_live_guest below.
  # x86_64 (and the fallback): plv_live_guest, plv_live.cpp compiled again without the estimator for a
  # static baseline x86-64 binary (the host's plv_live is -march=native). plv_live reads its config with
  # yaml-cpp: statically linked where the static libyaml-cpp.a exists (the host's libyaml-cpp-dev,
  # cmake/yaml_cpp.cmake). For arm64 Debian ships libyaml-cpp.a only in libyaml-cpp-dev:arm64, which
  # cannot be installed next to the amd64 one: there it is linked dynamically against the arm64 runtime
  # (libyaml-cpp0.7:arm64).
  set(_app ${PROJECT_SOURCE_DIR}/apps)
  set(_plv_guest_estimator OFF)
  if(_plv_qemu_arch STREQUAL aarch64 AND TARGET plv_live AND TARGET plv_live_vio)
    set(_plv_guest_estimator ON)
  elseif(_plv_qemu_arch STREQUAL aarch64)
    message(STATUS "tests/drivers: no aarch64 plv_live with the estimator (PLV_BUILD_APPS=OFF or no engine): the "
                   "QEMU guest runs the record-only plv_live_guest")
  endif()
  set(_plv_guest_static_yaml ${PLV_YAML_CPP_STATIC})
  set(_plv_guest_libdirs "")
  if(NOT _plv_guest_static_yaml)
    if(NOT CMAKE_CROSSCOMPILING)
      message(FATAL_ERROR "tests/drivers: no static libyaml-cpp.a for the ${_plv_qemu_arch} QEMU guest's plv_live "
                          "(libyaml-cpp-dev ships it; ./plv.sh setup)")
    endif()
    # The cross toolchain's glibc and libstdc++ first (what the program is linked against), then the
    # Debian multiarch folder (libyaml-cpp.so.0.7).
    set(_plv_guest_libdirs --libdir ${PLV_CROSS_ROOT}/lib --libdir ${PLV_CROSS_MULTIARCH_LIBDIR})
    message(STATUS "tests/drivers: no static yaml-cpp for ${_plv_qemu_arch}, the QEMU guest's plv_live is linked "
                   "dynamically (its libraries go into the guest)")
  endif()
  # The record-only guest plv_live (no OpenCV, no estimator: PLV_LIVE_HAVE_ESTIMATOR is not set).
  if(NOT _plv_guest_estimator)
    add_executable(plv_live_guest ${_app}/live/plv_live.cpp ${_app}/common/src/cli.cpp ${_app}/live/live_config.cpp
      ${_app}/live/asl_recorder.cpp ${_app}/live/png_writer.cpp ${_app}/live/live_sources.cpp ${_app}/live/record_only.cpp
      ${_drv}/v4l2/src/frame_convert.cpp ${_drv}/v4l2/src/v4l2_camera.cpp
      ${_drv}/can/src/can_imu_protocol.cpp ${_drv}/can/src/can_imu_source.cpp
      ${_drv}/spi/src/adis16448.cpp ${_drv}/spi/src/spidev_transport.cpp
      ${PROJECT_SOURCE_DIR}/platform/src/clock_sync.cpp ${PROJECT_SOURCE_DIR}/platform/src/fixed_rate_loop.cpp
      ${PROJECT_SOURCE_DIR}/platform/src/wakeup.cpp
      ${PROJECT_SOURCE_DIR}/platform/src/histogram.cpp
      ${PROJECT_SOURCE_DIR}/core/yaml/src/yaml_file.cpp)
    target_include_directories(plv_live_guest PRIVATE ${PROJECT_SOURCE_DIR}/core/yaml/include)
    if(_plv_guest_static_yaml)
      target_link_libraries(plv_live_guest PRIVATE plv::yaml_cpp_static)
      target_link_options(plv_live_guest PRIVATE -static)
    else()
      target_link_libraries(plv_live_guest PRIVATE plv::yaml_cpp)
    endif()
  endif()
  add_executable(plv_can_imu_sender_guest ${_app}/can_sender/plv_can_imu_sender.cpp ${_app}/common/src/cli.cpp
    ${_drv}/can/src/can_imu_protocol.cpp ${_drv}/can/src/can_sender.cpp)
  # Its command line: CLI11 (header-only) and plv/cli/cli.hpp.
  include(${PROJECT_SOURCE_DIR}/cmake/plv_cli11.cmake)
  target_include_directories(plv_can_imu_sender_guest PRIVATE ${_app}/common/include)
  target_link_libraries(plv_can_imu_sender_guest PRIVATE plv_cli11)
  set(_plv_guest_targets plv_can_imu_sender_guest)
  if(NOT _plv_guest_estimator)
    list(APPEND _plv_guest_targets plv_live_guest)
  endif()
  foreach(_t ${_plv_guest_targets})
    plv_set_warnings(${_t})
    target_include_directories(${_t} PRIVATE ${_app}/live
      ${_drv}/can/include ${_drv}/spi/include ${_drv}/v4l2/include ${_drv}/common/include
      ${PROJECT_SOURCE_DIR}/platform/include)
    if(_plv_qemu_arch STREQUAL x86_64)
      target_compile_options(${_t} PRIVATE -march=x86-64 -mtune=generic)
    endif()
    find_package(Threads REQUIRED)
    target_link_libraries(${_t} PRIVATE plv::time Threads::Threads)
  endforeach()
  target_link_options(plv_can_imu_sender_guest PRIVATE -static)
  if(NOT _plv_guest_estimator)
    # plv_live.cpp parses its command line with CLI11 (header-only, architecture independent) through
    # plv/cli/cli.hpp (apps/common/src/cli.cpp, compiled in above). A cross
    # compiler does not search the host's /usr/include, and adding all of it would mix in the host's libc
    # headers: the guest gets a folder holding only a link to the CLI/ headers.
    find_path(PLV_CLI11_INCLUDE_DIR CLI/CLI.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
    if(NOT PLV_CLI11_INCLUDE_DIR)
      message(FATAL_ERROR "tests/drivers: CLI11 headers (CLI/CLI.hpp, libcli11-dev) not found for plv_live_guest")
  endif()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli11_include)
  file(CREATE_LINK ${PLV_CLI11_INCLUDE_DIR}/CLI ${CMAKE_CURRENT_BINARY_DIR}/cli11_include/CLI SYMBOLIC)
  target_include_directories(plv_live_guest SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/cli11_include)
  target_include_directories(plv_live_guest PRIVATE ${_app}/common/include)  # plv/cli/cli.hpp
  set_target_properties(plv_live_guest PROPERTIES OUTPUT_NAME plv_live RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/guest)
  endif()
  set_target_properties(plv_can_imu_sender_guest PROPERTIES OUTPUT_NAME plv_can_imu_sender
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/guest)
  # e2e_live.sh's mode (/opt/e2e_mode in the guest): which plv_live it was given.
  if(_plv_guest_estimator)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/guest/e2e_mode "estimator\n")
    set(_plv_guest_live $<TARGET_FILE:plv_live> ${CMAKE_CURRENT_SOURCE_DIR}/qemu/vivid_cam0.yaml
                        ${CMAKE_CURRENT_SOURCE_DIR}/qemu/static_imu0.yaml)
  else()
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/guest/e2e_mode "record-only\n")
    set(_plv_guest_live $<TARGET_FILE:plv_live_guest>)
  endif()
  set(_plv_guest_args ${CMAKE_CURRENT_SOURCE_DIR}/qemu/e2e_live.sh ${_plv_guest_libdirs}
                      --support ${_plv_guest_live} $<TARGET_FILE:plv_can_imu_sender_guest>
                      ${CMAKE_CURRENT_BINARY_DIR}/guest/e2e_mode)
  add_test(NAME drivers_qemu_${_plv_qemu_arch}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/qemu/run_qemu.sh ${_plv_qemu_arch}
                   ${CMAKE_BINARY_DIR}/qemu-${_plv_qemu_arch} $<TARGET_FILE:test_drivers_kernel> ${_plv_guest_args})
  # COST: ~20-35 s (boot + tests in the guest); started early in a fresh clone. RESOURCE_LOCK both_cores:
  # the guest's multi-threaded TCG keeps both cores busy (plv_add_test's RESOURCE_LOCK).
  set_tests_properties(drivers_qemu_${_plv_qemu_arch} PROPERTIES LABELS qemu SKIP_RETURN_CODE 77 TIMEOUT 240 COST 25
                                                    RESOURCE_LOCK both_cores)
endif()

# Drivers (drivers/). The EuRoC replay driver and its PNG decoder, on every target. The decoder's test
# encodes its PNGs with zlib (every row filter, real deflate data).
if(TARGET plv_drivers_euroc AND PLV_HAVE_EUROC_REPLAY)
  if(CMAKE_CROSSCOMPILING)
    find_library(PLV_ZLIB_LIB NAMES z PATHS "${PLV_CROSS_MULTIARCH_LIBDIR}" NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
    if(NOT PLV_ZLIB_LIB)
      message(FATAL_ERROR "tests/drivers: no target zlib in ${PLV_CROSS_MULTIARCH_LIBDIR} (zlib1g-dev:arm64, ./plv.sh setup)")
    endif()
    add_library(plv_test_zlib SHARED IMPORTED)
    set_target_properties(plv_test_zlib PROPERTIES IMPORTED_LOCATION "${PLV_ZLIB_LIB}")
    set(_zlib plv_test_zlib)
  else()
    find_package(ZLIB REQUIRED)
    set(_zlib ZLIB::ZLIB)
  endif()
  plv_add_test(test_drivers_euroc SOURCES test_euroc_dataset.cpp test_euroc_replay_source.cpp test_png_gray.cpp
               LIBS plv::drivers_euroc plv::render opencv_core ${_zlib})
  target_compile_definitions(test_drivers_euroc PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
endif()
