# plv::drivers_euroc: the ASL / EuRoC folder reader and its ImuSource / CameraSource replay.
if(NOT TARGET plv_frontend)
  message(STATUS "drivers/euroc: plv_frontend not built, EuRoC replay driver skipped")
  return()
endif()
# The ASL readers (CSV, YAML) build on every target. The replay sources decode PNGs with OpenCV
# imgcodecs, which the aarch64 OpenCV subset lacks: host only for now.
add_library(plv_drivers_euroc STATIC
  src/dataset.cpp
  src/sensor_yaml.cpp
)
add_library(plv::drivers_euroc ALIAS plv_drivers_euroc)
target_include_directories(plv_drivers_euroc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_drivers_euroc PUBLIC plv::frontend plv::eval plv::platform PRIVATE plv::yaml)
if(NOT CMAKE_CROSSCOMPILING)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  target_sources(plv_drivers_euroc PRIVATE src/replay_source.cpp)
  target_link_libraries(plv_drivers_euroc PRIVATE opencv_core opencv_imgcodecs)
  set(PLV_HAVE_EUROC_REPLAY ON CACHE INTERNAL "drivers/euroc replay sources built")
else()
  message(STATUS "drivers/euroc: cross build, replay sources (PNG decoding with imgcodecs) skipped")
  set(PLV_HAVE_EUROC_REPLAY OFF CACHE INTERNAL "drivers/euroc replay sources built")
endif()
plv_set_warnings(plv_drivers_euroc)
