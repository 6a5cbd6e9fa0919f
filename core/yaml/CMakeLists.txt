# plv::yaml: one YAML file through yaml-cpp with "name:line: reason" errors, shared by the readers of
# EuRoC/Kalibr calibration files (core/frontend, drivers/euroc) and of plv_live's config (apps/live).
add_library(plv_yaml STATIC src/yaml_file.cpp)
add_library(plv::yaml ALIAS plv_yaml)
target_include_directories(plv_yaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_yaml PUBLIC plv::yaml_cpp)
plv_set_warnings(plv_yaml)
