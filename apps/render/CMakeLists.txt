# plv_render: renders a synthetic EuRoC/ASL sequence (core/render) and prints how long it took.
add_executable(plv_render plv_render.cpp)
target_link_libraries(plv_render PRIVATE plv::render)
plv_set_warnings(plv_render)
set_target_properties(plv_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
