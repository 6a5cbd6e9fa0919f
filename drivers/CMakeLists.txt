# drivers/: sensor drivers behind the platform's ImuSource / CameraSource (docs/drivers.md).
# Each driver lives in its own folder with its own CMakeLists.txt; every such folder is added,
# alphabetically, so drivers can be added without editing this file.
file(GLOB _plv_driver_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _plv_driver_lists)
foreach(_list IN LISTS _plv_driver_lists)
  get_filename_component(_dir ${_list} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()
