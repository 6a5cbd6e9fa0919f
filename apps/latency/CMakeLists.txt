# plv_latency: the threaded runtime with the VIO engine on a dataset, paced in real time; latency table,
# latency.csv, summary.json, latency.png (docs/platform.md). Where the replay library is (host, aarch64).
if(NOT TARGET plv_app_replay)
  message(STATUS "apps/latency: plv_app_replay not built, plv_latency skipped")
  return()
endif()
add_executable(plv_latency plv_latency.cpp)
target_link_libraries(plv_latency PRIVATE plv_app_replay plv_app_rt plv::platform plv::alloc_counter plv::cli)
plv_set_warnings(plv_latency)
set_target_properties(plv_latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
