# plv::camera: the one camera model (plv/camera/camera_model.hpp), Eigen only (no OpenCV), so the front
# end, the image-level simulator (core/render) and the VIO engine's calibration share it.
add_library(plv_camera STATIC src/camera_model.cpp src/camera_model_radtan.cpp src/euroc_cam0.cpp)
add_library(plv::camera ALIAS plv_camera)
target_include_directories(plv_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_camera PUBLIC Eigen3::Eigen)
# As every Eigen user of the project (the estimator's definition, core/estimator/CMakeLists.txt).
target_compile_definitions(plv_camera PUBLIC EIGEN_MPL2_ONLY)
# The renderer's evaluation is compiled as the renderer is (core/render: no fused multiply-add
# contraction, so rendered images are bit-identical on x86-64 and aarch64); the front end's keeps the
# front end's flags. With an option of its own that file cannot reuse the precompiled Eigen header
# (cmake/pch.cmake: GCC would reject it), so it parses its headers itself.
# euroc_cam0.cpp (the rendered camera: the nearest rotation of the printed T_BS by an SVD) likewise.
set_source_files_properties(src/camera_model_radtan.cpp src/euroc_cam0.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                                                                                    SKIP_PRECOMPILE_HEADERS ON)
plv_set_warnings(plv_camera)
