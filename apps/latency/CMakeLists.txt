# plv_latency: the threaded runtime with the VIO engine on a dataset, paced in real time; latency table,
# latency.csv, summary.json, latency.png (docs/platform.md). Host only (needs the replay library).
if(NOT TARGET plv_replay_lib)
  message(STATUS "apps/latency: plv_replay_lib not built, plv_latency skipped")
  return()
endif()
# The latency report as a library: plv_live (apps/live) writes the same table and files.
add_library(plv_latency_report STATIC latency_report.cpp)
target_include_directories(plv_latency_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_latency_report PUBLIC plv::platform)
if(TARGET plv_plot)
  target_link_libraries(plv_latency_report PRIVATE plv_plot)
  target_compile_definitions(plv_latency_report PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_latency_report)
add_executable(plv_latency plv_latency.cpp)
target_link_libraries(plv_latency PRIVATE plv_latency_report plv_replay_lib plv::platform plv::alloc_counter)
plv_set_warnings(plv_latency)
set_target_properties(plv_latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
