# The vision front end (OpenCV): the camera model's files (camera_yaml, kalibr_camchain; the model itself
# is plv::camera, core/camera), KLT point tracks, LSD line tracks with our own
# LBD-like descriptor, Manhattan vanishing points. The estimator never includes it.
# Only OpenCV core, imgproc, video, calib3d and features2d are used, the subset the aarch64 target has
# (no contrib, no imgcodecs); reading PNGs is left to tests and programs.
if(CMAKE_CROSSCOMPILING)
  # Debian multiarch libraries by explicit path (no target OpenCVConfig.cmake), see the module.
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/opencv_multiarch.cmake)
  plv_import_multiarch_opencv(_plv_have_opencv core imgproc video calib3d features2d)
  if(NOT _plv_have_opencv)
    message(STATUS "core/frontend: cross build without the target's OpenCV subset, front end skipped")
    return()
  endif()
  set(OpenCV_INCLUDE_DIRS "")  # carried by the imported targets
else()
  find_package(OpenCV REQUIRED COMPONENTS core imgproc video calib3d features2d)
endif()

add_library(plv_frontend STATIC
  src/camera_yaml.cpp
  src/kalibr_camchain.cpp
  src/undistort.cpp
  src/point_tracker.cpp
  src/level_line_detector.cpp
  src/line_detector.cpp
  src/line_descriptor.cpp
  src/line_matcher.cpp
  src/line_tracker.cpp
  src/vanishing_points.cpp
  src/frontend.cpp
  src/estimator_adapter.cpp
  src/evaluation.cpp
)
add_library(plv::frontend ALIAS plv_frontend)
target_include_directories(plv_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
if(OpenCV_INCLUDE_DIRS)
  target_include_directories(plv_frontend SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
endif()
# The estimator's headers give the observation and IMU types the adapter fills, the platform's the sensor
# boundary's IMU sample it converts (the dependency goes this way only: neither sees the front end).
target_link_libraries(plv_frontend PRIVATE plv::yaml)
target_link_libraries(plv_frontend PUBLIC plv::camera plv::estimator plv::platform opencv_core opencv_imgproc opencv_video opencv_calib3d
                                          opencv_features2d)
plv_set_warnings(plv_frontend)
