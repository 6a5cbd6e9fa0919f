# plv_replay (EuRoC / ASL replay through drivers -> front end -> filter, with evaluation) and plv_eval
# (the same metrics for any TUM trajectory). Host only: the replay driver needs the front end.
if(NOT TARGET plv_drivers_euroc)
  message(STATUS "apps/replay: plv_drivers_euroc not built, plv_replay / plv_eval skipped")
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core)
# The pipeline and the metrics as a library, so tests/replay runs exactly what the program runs.
# vio_engine.cpp is the only translation unit that instantiates plv::Filter<20>.
add_library(plv_replay_lib STATIC replay_pipeline.cpp vio_engine.cpp vio_config.cpp load_sequence.cpp replay_metrics.cpp replay_report.cpp)
target_include_directories(plv_replay_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_replay_lib PUBLIC plv::drivers_euroc plv::platform plv::frontend plv::filter plv::eval plv::init
                                            plv::sim_core opencv_core)
if(TARGET plv_plot)
  target_link_libraries(plv_replay_lib PRIVATE plv_plot)
  target_compile_definitions(plv_replay_lib PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_replay_lib)

# The program plv_eval is target plv_eval_app (the library core/eval is target plv_eval).
add_executable(plv_replay plv_replay.cpp)
add_executable(plv_eval_app plv_eval.cpp)
target_link_libraries(plv_eval_app PRIVATE plv::cli)  # its command line (CLI11)
set_target_properties(plv_eval_app PROPERTIES OUTPUT_NAME plv_eval)
foreach(_app plv_replay plv_eval_app)
  target_link_libraries(${_app} PRIVATE plv_replay_lib)
  plv_set_warnings(${_app})
  set_target_properties(${_app} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
endforeach()
