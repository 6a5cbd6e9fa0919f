# The image-level simulator (Eigen only, no OpenCV): a ray-cast room seen through EuRoC's distorted
# cam0, a smooth trajectory with an exact IMU, and the writer of complete ASL / EuRoC folders
# (with its own stored-deflate PNG encoder). The program is apps/render/plv_render.
add_library(plv_render_core STATIC
  src/material.cpp
  src/scene.cpp
  src/room_trajectory.cpp
  src/renderer.cpp
  src/png.cpp
  src/sequence.cpp
  src/render_args.cpp
)
add_library(plv::render ALIAS plv_render_core)
target_include_directories(plv_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_render_core PUBLIC plv_sim_core plv::camera plv::estimator Eigen3::Eigen)
# No fused multiply-add contraction: images and IMU files are then bit-identical on x86-64 and aarch64.
target_compile_options(plv_render_core PRIVATE -ffp-contract=off)
plv_set_warnings(plv_render_core)
