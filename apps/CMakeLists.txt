# The programs, one folder each (apps/<name>/CMakeLists.txt); a new program adds its line here.
# No program links another program's folder: shared code is in common/ (plv_app_rt, plv_app_vio, plv_app_replay),
# which comes first.
add_subdirectory(common)
# plv_live_lib (and plv_live_vio where the engine is built) are libraries the tests link too.
add_subdirectory(live)
if(PLV_APPS_LIBRARIES_ONLY)
  # PLV_BUILD_APPS=OFF with tests (top-level CMakeLists.txt): only the libraries the tests link, no
  # program (apps/live then skips its executable).
  return()
endif()

# What runs on the robot (the aarch64 bundle installs these: docs/deploy.md).
add_subdirectory(can_sender)
add_subdirectory(platform_check)
add_subdirectory(replay)
add_subdirectory(latency)

# Development tools of the host: the renderer and the simulation study (they make data and figures, a
# board does not need them), the front-end benchmark (OpenCV imgcodecs, which the arm64 OpenCV subset
# lacks) and the Google Benchmark programs.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(frontend)
  add_subdirectory(bench)
endif()
