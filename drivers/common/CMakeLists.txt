# Helpers shared by the drivers (header-only).
add_library(plv_drivers_common INTERFACE)
add_library(plv::drivers_common ALIAS plv_drivers_common)
target_include_directories(plv_drivers_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
