# platform_check: timer wake-up jitter (cyclictest-style) with and without the real-time setup, and the
# cost of the platform primitives; prints the latency table (docs/platform.md).
add_executable(platform_check platform_check.cpp)
target_link_libraries(platform_check PRIVATE plv::platform plv::cli)
plv_set_warnings(platform_check)
