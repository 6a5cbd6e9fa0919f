# platform/: OS-facing real-time runtime (docs/platform.md). C++ standard library and POSIX/Linux only.
find_package(Threads REQUIRED)

add_library(plv_platform STATIC
  src/clock_sync.cpp
  src/fixed_rate_loop.cpp
  src/histogram.cpp
  src/jitter.cpp
  src/rt_setup.cpp
  src/thread.cpp
  src/wakeup.cpp
)
add_library(plv::platform ALIAS plv_platform)
target_include_directories(plv_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# plv::time (core/time, header-only, standard library only): the platform depends on nothing else of core.
target_link_libraries(plv_platform PUBLIC plv::time Threads::Threads)
plv_set_warnings(plv_platform)

# Opt-in allocation counter: linking it replaces the program's global allocation functions
# (plv/platform/alloc_counter.hpp). Tests and benchmarks only.
add_library(plv_alloc_counter STATIC src/alloc_counter.cpp)
add_library(plv::alloc_counter ALIAS plv_alloc_counter)
target_include_directories(plv_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
plv_set_warnings(plv_alloc_counter)
