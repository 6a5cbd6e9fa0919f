# The estimator: Eigen only, no heap after construction.
add_library(plv_estimator STATIC
  src/gemm.cpp
  src/dense_kernels.cpp
  src/imu_propagator.cpp
  src/chi2.cpp
  src/line_triangulation.cpp
)
add_library(plv::estimator ALIAS plv_estimator)
target_include_directories(plv_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_estimator PUBLIC plv::time Eigen3::Eigen)
# Eigen must never allocate behind our back in debug builds (EIGEN_RUNTIME_NO_MALLOC lets tests
# forbid it at run time); large fixed-size objects must not be created on the stack.
target_compile_definitions(plv_estimator PUBLIC EIGEN_MPL2_ONLY)
plv_set_warnings(plv_estimator)

# plv::filter: the robot's window, Filter<kRobotWindow> (robot_window.hpp, 20 clones), instantiated once
# (filter.hpp declares it extern). Link it wherever that filter is used; other window sizes are
# instantiated where they are used.
add_library(plv_filter STATIC src/filter_20.cpp)
add_library(plv::filter ALIAS plv_filter)
target_link_libraries(plv_filter PUBLIC plv_estimator)
plv_set_warnings(plv_filter)
