# drivers/: sensor drivers. Each implements plv/platform/sensor_source.hpp (ImuSource, CameraSource).
# euroc/: the ASL / EuRoC dataset replay (reader + replay sources). Host only: it needs the front end's
# camera model and OpenCV imgcodecs for the PNGs.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/euroc/CMakeLists.txt)
  add_subdirectory(euroc)
endif()
