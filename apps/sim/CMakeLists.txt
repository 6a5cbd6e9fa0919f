# plv_sim: Monte-Carlo consistency study of the filter on the simulated circle scenario (paper Sec. VII-A).
add_executable(plv_sim plv_sim.cpp)
target_link_libraries(plv_sim PRIVATE plv_sim_study)
if(TARGET plv_plot)
  target_link_libraries(plv_sim PRIVATE plv_plot)
  target_compile_definitions(plv_sim PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_sim)
# plv.sh runs build/<preset>/apps/plv_sim.
set_target_properties(plv_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
