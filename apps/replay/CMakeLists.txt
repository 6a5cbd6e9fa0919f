# plv_replay (EuRoC / ASL replay through drivers -> front end -> filter, with evaluation) and plv_eval
# (the same metrics for any TUM trajectory). Where the EuRoC replay sources and the VIO engine are
# (apps/common's plv_app_replay, core/vio): host and aarch64.
if(NOT TARGET plv_app_replay)
  message(STATUS "apps/replay: plv_app_replay not built, plv_replay / plv_eval skipped")
  return()
endif()
add_executable(plv_replay plv_replay.cpp)
target_link_libraries(plv_replay PRIVATE plv_app_replay plv::cli)
plv_set_warnings(plv_replay)
set_target_properties(plv_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
# plv_eval scores a TUM trajectory against ground truth: an analysis tool of the development machine, which
# a board does not need (the aarch64 bundle leaves it out, docs/deploy.md).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
# The program plv_eval is target plv_eval_app (the library core/eval is target plv_eval).
add_executable(plv_eval_app plv_eval.cpp)
target_link_libraries(plv_eval_app PRIVATE plv::cli)  # its command line (CLI11)
set_target_properties(plv_eval_app PROPERTIES OUTPUT_NAME plv_eval)
target_link_libraries(plv_eval_app PRIVATE plv_app_replay)
plv_set_warnings(plv_eval_app)
set_target_properties(plv_eval_app PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
