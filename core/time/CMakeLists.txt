# plv::time: the project's one timestamp type and its unit conversions (plv/time.hpp, docs/conventions.md
# "Time"). Header-only, C++ standard library only (no Eigen), so both the estimator (core/estimator) and
# the OS-facing runtime (platform/) use it without depending on each other.
add_library(plv_time INTERFACE)
add_library(plv::time ALIAS plv_time)
target_include_directories(plv_time INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
