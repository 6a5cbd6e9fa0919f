# Filter initialization (Eigen only): static (standstill) and dynamic (moving) initialization and the ground-truth start used
# for evaluation. Separate from the filter's hot code; depends on the estimator's basic types only.
add_library(plv_init STATIC src/gravity_alignment.cpp src/standstill.cpp src/static_init.cpp src/dynamic_init.cpp
            src/dynamic_init_imu.cpp src/dynamic_init_parallax.cpp src/dynamic_init_linear.cpp
            src/dynamic_init_refine.cpp src/dynamic_init_covariance.cpp src/dynamic_init_steps.cpp
            src/dynamic_init_jacobians.cpp)
add_library(plv::init ALIAS plv_init)
target_include_directories(plv_init PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_init PUBLIC plv::estimator Eigen3::Eigen)
plv_set_warnings(plv_init)
