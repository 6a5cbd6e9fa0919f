# plv_render: renders a synthetic EuRoC/ASL sequence (core/render) and prints how long it took.
# Its command line is a library of its own so tests/apps runs the real parser.
add_library(plv_render_cli STATIC render_cli.cpp)
target_include_directories(plv_render_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plv_render_cli PUBLIC plv::render PRIVATE plv::cli)
plv_set_warnings(plv_render_cli)
add_executable(plv_render plv_render.cpp)
target_link_libraries(plv_render PRIVATE plv_render_cli plv::render)
plv_set_warnings(plv_render)
set_target_properties(plv_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
