# Image-level simulator (core/render): geometry, trajectory and IMU, PNG, arguments, whole sequences.
plv_add_test(test_render
  SOURCES test_geometry.cpp test_trajectory.cpp test_png.cpp test_args.cpp test_sequence.cpp
  LIBS plv::render)
# Against the front end's independent camera model and EuRoC reader, and OpenCV's PNG decoder
# (host only: the arm64 OpenCV subset has no imgcodecs).
if(TARGET plv_drivers_euroc AND NOT CMAKE_CROSSCOMPILING)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  plv_add_test(test_render_frontend SOURCES test_against_frontend.cpp
               LIBS plv::render plv::frontend plv::drivers_euroc opencv_imgcodecs)
  target_compile_definitions(test_render_frontend PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
endif()
