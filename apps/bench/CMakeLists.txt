# Google Benchmark programs: they print figures; tests never time anything.
if(NOT PLV_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_estimator bench_estimator.cpp bench_lines.cpp)
plv_set_warnings(bench_estimator)
target_link_libraries(bench_estimator PRIVATE plv::filter benchmark::benchmark)
