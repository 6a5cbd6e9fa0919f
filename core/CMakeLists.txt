# core/: the estimator (Eigen only), the vision front end (OpenCV), which the estimator never includes,
# and vio/, the VIO system that composes them (the engine; its OpenCV-free part, the variants, is what
# sim/ links).
# time/: plv::time, the one timestamp type (header-only, no Eigen), shared with platform/.
add_subdirectory(time)
add_subdirectory(estimator)
# camera/: plv::camera, the one camera model (Eigen only), shared by frontend/, render/ and vio/.
add_subdirectory(camera)
add_subdirectory(yaml)
add_subdirectory(eval)
add_subdirectory(init)
add_subdirectory(health)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/frontend/CMakeLists.txt)
  add_subdirectory(frontend)
endif()
add_subdirectory(vio)
