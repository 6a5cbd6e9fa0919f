# Each program group lives in its own folder with its own CMakeLists.txt (apps/<name>/CMakeLists.txt).
# common/ (code shared by the programs) comes first; any other folder with a CMakeLists.txt is added
# after it, alphabetically.
# No program links another program's folder: shared code is in common/ (plv_app_rt, plv_app_replay).
set(PLV_APP_DIRS common)
if(PLV_APPS_LIBRARIES_ONLY)
  # PLV_BUILD_APPS=OFF with tests (top-level CMakeLists.txt): only the libraries the tests link, no
  # program (apps/common has libraries only; apps/live skips its executable).
  list(APPEND PLV_APP_DIRS live)
endif()

file(GLOB _plv_app_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(_list IN LISTS _plv_app_lists)
  if(PLV_APPS_LIBRARIES_ONLY)
    break()
  endif()
  get_filename_component(_dir ${_list} DIRECTORY)
  if(NOT _dir IN_LIST PLV_APP_DIRS)
    list(APPEND PLV_APP_DIRS ${_dir})
  endif()
endforeach()

foreach(_dir IN LISTS PLV_APP_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
