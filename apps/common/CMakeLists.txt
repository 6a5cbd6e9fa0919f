# Code shared by the programs.

# plv_plot: PNG line/scatter plots (OpenCV core, imgproc, imgcodecs). Skipped when OpenCV is not
# available (e.g. the aarch64 cross build); programs then build without their figures.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  add_library(plv_plot STATIC src/plot.cpp)
  add_library(plv::plot ALIAS plv_plot)
  target_include_directories(plv_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(plv_plot SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(plv_plot PRIVATE ${OpenCV_LIBS})
  plv_set_warnings(plv_plot)
else()
  message(STATUS "apps/common: OpenCV not found, plv_plot (PNG figures) disabled")
endif()

# plv_cli: the programs' command lines (CLI11) with strict number validators (plv/cli/cli.hpp).
include(${PROJECT_SOURCE_DIR}/cmake/plv_cli11.cmake)
add_library(plv_cli STATIC src/cli.cpp)
add_library(plv::cli ALIAS plv_cli)
target_include_directories(plv_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_cli PUBLIC plv_cli11)
plv_set_warnings(plv_cli)
