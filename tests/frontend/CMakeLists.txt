# Vision front end (core/frontend). Skipped when the library is not built (a cross build without
# the target's OpenCV subset).
if(NOT TARGET plv_frontend)
  message(STATUS "tests/frontend: plv_frontend not built, front-end tests skipped")
  return()
endif()

# COST: CameraYaml.FuzzMutationsGiveErrorsNotCrashes takes ~27 s under qemu-aarch64 (plv_add_test).
plv_add_test(test_frontend_camera SOURCES test_camera_model.cpp test_camera_yaml.cpp test_kalibr_camchain.cpp
             LIBS plv::frontend opencv_calib3d COST 30)
plv_add_test(test_frontend_units SOURCES test_point_tracker.cpp test_line_descriptor.cpp test_line_matcher.cpp
             test_vanishing_points.cpp test_estimator_adapter.cpp test_line_tracker.cpp
             test_level_line_detector.cpp
             LIBS plv::frontend plv::drivers_euroc)
plv_add_test(test_frontend_no_alloc SOURCES test_no_alloc.cpp LIBS plv::frontend plv::alloc_counter)
# A few real frames through the whole front end on every target (host and aarch64 under qemu),
# checked against invariants and the host's figures stored in data/portable_golden.txt.
plv_add_test(test_frontend_portable SOURCES test_portable.cpp LIBS plv::frontend plv::drivers_euroc)
target_compile_definitions(test_frontend_portable PRIVATE
                           PLV_PORTABLE_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/data/portable_golden.txt")
set(_euroc_tests test_frontend_camera test_frontend_portable test_frontend_units)
if(NOT CMAKE_CROSSCOMPILING)
  # The whole clips (too slow under qemu); they read PNGs with imgcodecs, a host-only test dependency.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
  plv_add_test(test_frontend_euroc SOURCES test_euroc.cpp LIBS plv::frontend plv::drivers_euroc opencv_imgcodecs)
  list(APPEND _euroc_tests test_frontend_euroc)
endif()
# The real clips live next to the repository (../shared/data/euroc); tests skip when it is absent.
foreach(_t ${_euroc_tests})
  target_compile_definitions(${_t} PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
endforeach()
