# Each test area lives in its own folder with its own CMakeLists.txt (tests/<area>/CMakeLists.txt),
# so engineers can add areas without editing this file. Known areas come first, in this order;
# any other folder with a CMakeLists.txt is added after them, alphabetically.
set(PLV_TEST_AREAS estimator sim platform drivers)

file(GLOB _plv_test_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(_list IN LISTS _plv_test_lists)
  get_filename_component(_area ${_list} DIRECTORY)
  if(NOT _area IN_LIST PLV_TEST_AREAS)
    list(APPEND PLV_TEST_AREAS ${_area})
  endif()
endforeach()

foreach(_area IN LISTS PLV_TEST_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_area}/CMakeLists.txt)
    add_subdirectory(${_area})
  endif()
endforeach()
