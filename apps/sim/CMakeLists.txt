# plv_sim: Monte-Carlo consistency study of the filter on the simulated circle scenario (paper Sec. VII-A).
find_package(nlohmann_json 3 REQUIRED)
# summary.json (nlohmann-json) as a library of its own, so tests/apps checks the document.
add_library(plv_sim_summary STATIC sim_summary.cpp)
target_include_directories(plv_sim_summary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_sim_summary PUBLIC plv_sim_study PRIVATE nlohmann_json::nlohmann_json)
plv_set_warnings(plv_sim_summary)
add_executable(plv_sim plv_sim.cpp)
target_link_libraries(plv_sim PRIVATE plv_sim_summary plv_sim_study plv::cli)
if(TARGET plv_plot)
  target_link_libraries(plv_sim PRIVATE plv_plot)
  target_compile_definitions(plv_sim PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_sim)
# plv.sh runs build/<preset>/apps/plv_sim.
set_target_properties(plv_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
