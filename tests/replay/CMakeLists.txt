# The replay pipeline (apps/replay's library) on the real EuRoC clips; skips when they are absent.
if(NOT TARGET plv_replay_lib)
  return()
endif()
plv_add_test(test_replay SOURCES test_replay.cpp LIBS plv_replay_lib)
target_compile_definitions(test_replay PRIVATE PLV_EUROC_DIR="${CMAKE_SOURCE_DIR}/../shared/data/euroc")
if(TARGET plv_render_core)
  plv_add_test(test_replay_rendered SOURCES test_rendered.cpp LIBS plv_replay_lib plv::render)
endif()
