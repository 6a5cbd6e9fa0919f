# plv::drivers_euroc: the ASL / EuRoC folder reader, its PNG decoder (libpng) and its ImuSource /
# CameraSource replay. Built on every target: the decoder is libpng's, not OpenCV imgcodecs (which the
# aarch64 OpenCV subset lacks).
if(NOT TARGET plv_frontend)
  message(STATUS "drivers/euroc: plv_frontend not built, EuRoC replay driver skipped")
  set(PLV_HAVE_EUROC_REPLAY OFF CACHE INTERNAL "drivers/euroc replay sources built")
  return()
endif()
if(CMAKE_CROSSCOMPILING)
  # libpng-dev:arm64 from Debian multiarch (./plv.sh setup): no CMake config for the target, so the
  # library by explicit path; its headers (/usr/include/libpng16) are shared by all architectures.
  find_library(PLV_PNG_LIB NAMES png16 PATHS "${PLV_CROSS_MULTIARCH_LIBDIR}" NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  find_path(PLV_PNG_INCLUDE_DIR png.h PATHS /usr/include/libpng16 NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT PLV_PNG_LIB OR NOT PLV_PNG_INCLUDE_DIR)
    message(STATUS "drivers/euroc: no target libpng in ${PLV_CROSS_MULTIARCH_LIBDIR} (libpng-dev:arm64, "
                   "./plv.sh setup), EuRoC replay driver skipped")
    set(PLV_HAVE_EUROC_REPLAY OFF CACHE INTERNAL "drivers/euroc replay sources built")
    return()
  endif()
  add_library(plv_png SHARED IMPORTED)
  set_target_properties(plv_png PROPERTIES IMPORTED_LOCATION "${PLV_PNG_LIB}"
                                           INTERFACE_INCLUDE_DIRECTORIES "${PLV_PNG_INCLUDE_DIR}")
  # libpng's own dependency (libz) is found at link time in the same folder.
  set_property(TARGET plv_png PROPERTY INTERFACE_LINK_OPTIONS "LINKER:-rpath-link,${PLV_CROSS_MULTIARCH_LIBDIR}")
  set(_png plv_png)
else()
  find_package(PNG REQUIRED)
  set(_png PNG::PNG)
endif()
add_library(plv_drivers_euroc STATIC
  src/dataset.cpp
  src/sensor_yaml.cpp
  src/png_gray.cpp
  src/replay_source.cpp
)
add_library(plv::drivers_euroc ALIAS plv_drivers_euroc)
target_include_directories(plv_drivers_euroc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_drivers_euroc PUBLIC plv::frontend plv::eval plv::platform PRIVATE plv::yaml ${_png})
set(PLV_HAVE_EUROC_REPLAY ON CACHE INTERNAL "drivers/euroc replay sources built")
plv_set_warnings(plv_drivers_euroc)
