# V4L2 capture camera (CameraSource): pixel conversion and timestamp logic as pure functions.
add_library(plv_v4l2_camera STATIC
  src/frame_convert.cpp
  src/v4l2_camera.cpp
)
add_library(plv::v4l2_camera ALIAS plv_v4l2_camera)
target_include_directories(plv_v4l2_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_v4l2_camera PUBLIC plv::platform plv::drivers_common)
plv_set_warnings(plv_v4l2_camera)
