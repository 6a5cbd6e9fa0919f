# plv_frontend_bench: runs the vision front end over a EuRoC sequence, prints per-stage timing
# (mean/p99/max), feature counts, track lengths and ground-truth consistency figures, and optionally
# writes annotated PNGs (points green, lines blue, VPs and their lines red).
if(NOT TARGET plv_frontend)
  message(STATUS "apps/frontend: plv_frontend not built, plv_frontend_bench skipped")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(plv_frontend_bench plv_frontend_bench.cpp)
target_link_libraries(plv_frontend_bench PRIVATE plv::frontend plv::drivers_euroc plv::alloc_counter plv::cli opencv_imgcodecs)
target_compile_definitions(plv_frontend_bench PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
plv_set_warnings(plv_frontend_bench)
set_target_properties(plv_frontend_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
