# Drivers (drivers/). The EuRoC replay driver is host only (it needs the front end and OpenCV).
if(TARGET plv_drivers_euroc)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  plv_add_test(test_drivers_euroc SOURCES test_euroc_dataset.cpp test_euroc_replay_source.cpp
               LIBS plv::drivers_euroc opencv_core opencv_imgcodecs)
  target_compile_definitions(test_drivers_euroc PRIVATE PLV_EUROC_DIR="${CMAKE_SOURCE_DIR}/../shared/data/euroc")
endif()
