# core/: the estimator (Eigen only) and, later, the vision front end (OpenCV), which the estimator
# never includes.
add_subdirectory(estimator)
add_subdirectory(eval)
add_subdirectory(init)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/frontend/CMakeLists.txt)
  add_subdirectory(frontend)
endif()
