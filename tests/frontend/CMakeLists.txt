# Vision front end (core/frontend). Skipped when the library is not built (cross builds for now).
if(NOT TARGET plv_frontend)
  message(STATUS "tests/frontend: plv_frontend not built, front-end tests skipped")
  return()
endif()
# Tests read the EuRoC PNGs (imgcodecs is a test-only dependency; the library does not use it).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

plv_add_test(test_frontend_camera SOURCES test_camera_model.cpp test_camera_yaml.cpp test_euroc_dataset.cpp
             LIBS plv::frontend opencv_calib3d)
plv_add_test(test_frontend_units SOURCES test_point_tracker.cpp test_line_descriptor.cpp test_line_matcher.cpp
             test_vanishing_points.cpp test_estimator_adapter.cpp test_line_tracker.cpp LIBS plv::frontend)
plv_add_test(test_frontend_no_alloc SOURCES test_no_alloc.cpp LIBS plv::frontend plv::alloc_counter)
plv_add_test(test_frontend_euroc SOURCES test_euroc.cpp LIBS plv::frontend opencv_imgcodecs)
# The real clips live next to the repository (../shared/data/euroc); tests skip when it is absent.
foreach(_t test_frontend_camera test_frontend_euroc)
  target_compile_definitions(${_t} PRIVATE PLV_EUROC_DIR="${CMAKE_SOURCE_DIR}/../shared/data/euroc")
endforeach()
