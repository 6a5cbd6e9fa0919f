# The VIO system as a library (docs/replay.md, "Engine"): the composition root of core.
#   plv::vio_config: the filter variants and their names (variant.hpp). Eigen only, no OpenCV, so the
#                    measurement-level simulation (core/sim) links it on every target.
#   plv::vio:        the calibration struct, filter and front-end configuration, and the engine (front end
#                    + initialization + Filter<kRobotWindow> + zero-velocity updates). Links the front end
#                    (OpenCV); built where the front end is.
# core/vio never includes drivers/ or apps/: sensors come in as a Calibration, ground truth as a callback.
add_library(plv_vio_config STATIC src/variant.cpp)
add_library(plv::vio_config ALIAS plv_vio_config)
target_include_directories(plv_vio_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_vio_config PUBLIC plv::estimator)
plv_set_warnings(plv_vio_config)

if(NOT TARGET plv_frontend)
  message(STATUS "core/vio: plv_frontend not built, the VIO engine (plv::vio) skipped")
  return()
endif()
# engine.cpp is the only translation unit that uses plv::Filter<kRobotWindow> (instantiated in plv::filter).
add_library(plv_vio STATIC src/vio_config.cpp src/engine.cpp src/engine_health.cpp src/initialization.cpp)
add_library(plv::vio ALIAS plv_vio)
target_link_libraries(plv_vio PUBLIC plv_vio_config plv::frontend plv::filter plv::init plv::eval plv::platform plv::health)
plv_set_warnings(plv_vio)
