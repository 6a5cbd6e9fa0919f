# plv::drivers_euroc: the ASL / EuRoC folder reader and its ImuSource / CameraSource replay.
if(NOT TARGET plv_frontend)
  message(STATUS "drivers/euroc: plv_frontend not built (cross build), EuRoC replay driver skipped")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_library(plv_drivers_euroc STATIC
  src/dataset.cpp
  src/sensor_yaml.cpp
  src/replay_source.cpp
)
add_library(plv::drivers_euroc ALIAS plv_drivers_euroc)
target_include_directories(plv_drivers_euroc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_drivers_euroc PUBLIC plv::frontend plv::eval plv::platform PRIVATE opencv_core opencv_imgcodecs)
plv_set_warnings(plv_drivers_euroc)
