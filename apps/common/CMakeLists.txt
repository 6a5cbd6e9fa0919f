# Code shared by the programs (docs/replay.md, "Engine"; docs/platform.md). No program includes another
# program's header: what two of them use lives here, or in the library where it belongs (core/vio).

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

find_package(nlohmann_json REQUIRED)

# plv_app_rt (plv::app_rt): what the threaded programs (plv_latency, plv_live) share: the real-time
# process and thread setup (rt_policy), the latency report (table, latency.csv, summary.json,
# latency.png), the JSON writer. Platform only, so it builds wherever plv_live does.
add_library(plv_app_rt STATIC src/rt_policy.cpp src/latency_report.cpp src/json_output.cpp src/health_output.cpp
                              src/init_summary.cpp)
add_library(plv::app_rt ALIAS plv_app_rt)
target_include_directories(plv_app_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_app_rt PUBLIC plv::platform plv::health nlohmann_json::nlohmann_json)
if(TARGET plv_plot)
  target_link_libraries(plv_app_rt PRIVATE plv_plot)
  target_compile_definitions(plv_app_rt PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_app_rt)

# plv_app_vio (plv::app_vio): the VIO engine (core/vio) as the programs wire it, without the replay
# sources: EurocSequence -> Calibration / ground truth (euroc_vio, calibration_loader), loading and option
# checks (load_sequence, sequence_checks), trajectory metrics and the reports (replay_report,
# init_report). Built wherever the engine is (host and aarch64: OpenCV core/imgproc/video), so plv_live
# has its estimator mode on the board.
if(NOT TARGET plv_vio)
  message(STATUS "apps/common: plv::vio not built, plv_app_vio / plv_app_replay skipped")
  return()
endif()
add_library(plv_app_vio STATIC src/euroc_vio.cpp src/load_sequence.cpp src/calibration_loader.cpp
                               src/sequence_checks.cpp src/trajectory_metrics.cpp src/replay_report.cpp
                               src/init_report.cpp)
add_library(plv::app_vio ALIAS plv_app_vio)
target_link_libraries(plv_app_vio PUBLIC plv_app_rt plv::vio plv::drivers_euroc plv::eval plv::platform plv::health)
if(TARGET plv_plot)
  target_link_libraries(plv_app_vio PRIVATE plv_plot)
  target_compile_definitions(plv_app_vio PRIVATE PLV_HAVE_PLOT=1)
endif()
plv_set_warnings(plv_app_vio)

# plv_app_replay (plv::app_replay): the replay of an ASL folder through the VIO engine: plv_app_vio and
# the replay-source wiring (euroc_replay, replay_sources), run_replay / collect_result (replay_runner).
# Wherever drivers/euroc has its replay sources (PNG decoding with libpng): host and aarch64.
if(NOT PLV_HAVE_EUROC_REPLAY)
  message(STATUS "apps/common: the EuRoC replay sources not built, plv_app_replay skipped")
  return()
endif()
add_library(plv_app_replay STATIC src/euroc_replay.cpp src/replay_runner.cpp)
add_library(plv::app_replay ALIAS plv_app_replay)
target_link_libraries(plv_app_replay PUBLIC plv_app_vio)
plv_set_warnings(plv_app_replay)
