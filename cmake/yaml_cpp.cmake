# yaml-cpp (Debian libyaml-cpp-dev) as one target for the whole tree: plv::yaml_cpp. The YAML readers
# (core/frontend camera_yaml, drivers/euroc sensor_yaml, apps/live live_config) link it PRIVATE; no
# public header includes yaml-cpp.
#
# Host: find_package(yaml-cpp) (Debian's config defines the imported target yaml-cpp).
# Cross (aarch64): libyaml-cpp-dev:amd64 and :arm64 cannot be co-installed, and the toolchain only
# searches the cross root, so -- like core/frontend/cmake/opencv_multiarch.cmake for OpenCV -- the
# arm64 runtime (package libyaml-cpp0.7:arm64) is imported by full path and the headers are the
# amd64 package's: they are architecture independent (no generated config header; dll.h only
# switches on _WIN32/YAML_CPP_STATIC_DEFINE). /usr/include itself must not go on the cross
# compiler's include path (its glibc headers would shadow the target's), so the build tree gets
# an include folder holding only a link yaml-cpp -> /usr/include/yaml-cpp.
#
# plv::yaml_cpp_static: the static archive, for the statically linked QEMU guest programs
# (tests/drivers, plv_live_guest); PLV_YAML_CPP_STATIC is TRUE when it exists. Debian ships
# libyaml-cpp.a only in the -dev package, so the aarch64 guest has none.
set(PLV_YAML_CPP_STATIC FALSE)
if(NOT CMAKE_CROSSCOMPILING)
  find_package(yaml-cpp 0.6 REQUIRED CONFIG)
  add_library(plv_yaml_cpp INTERFACE)
  target_link_libraries(plv_yaml_cpp INTERFACE yaml-cpp)
  add_library(plv::yaml_cpp ALIAS plv_yaml_cpp)
  message(STATUS "yaml-cpp ${yaml-cpp_VERSION}: ${yaml-cpp_DIR}")
  get_target_property(_plv_yaml_inc yaml-cpp INTERFACE_INCLUDE_DIRECTORIES)
  find_library(PLV_YAML_CPP_STATIC_LIB NAMES libyaml-cpp.a PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
               NO_DEFAULT_PATH)
else()
  set(_plv_yaml_libdir "${PLV_CROSS_MULTIARCH_LIBDIR}")
  if(NOT _plv_yaml_libdir)
    set(_plv_yaml_libdir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  endif()
  set(PLV_YAML_CPP_HEADERS /usr/include/yaml-cpp CACHE PATH "yaml-cpp headers (architecture independent)")
  find_library(PLV_YAML_CPP_LIB NAMES yaml-cpp libyaml-cpp.so.0.7 PATHS "${_plv_yaml_libdir}" NO_DEFAULT_PATH
               NO_CMAKE_FIND_ROOT_PATH)
  if(NOT EXISTS "${PLV_YAML_CPP_HEADERS}/yaml.h" OR NOT PLV_YAML_CPP_LIB)
    message(FATAL_ERROR "yaml-cpp for the cross build: need ${PLV_YAML_CPP_HEADERS}/yaml.h (libyaml-cpp-dev) and "
                        "${_plv_yaml_libdir}/libyaml-cpp.so.0.7 (libyaml-cpp0.7:arm64); ./plv.sh setup installs both")
  endif()
  set(_plv_yaml_inc "${CMAKE_BINARY_DIR}/_deps/yaml-cpp-include")
  file(MAKE_DIRECTORY "${_plv_yaml_inc}")
  file(CREATE_LINK "${PLV_YAML_CPP_HEADERS}" "${_plv_yaml_inc}/yaml-cpp" SYMBOLIC)
  add_library(plv::yaml_cpp SHARED IMPORTED GLOBAL)
  set_target_properties(plv::yaml_cpp PROPERTIES IMPORTED_LOCATION "${PLV_YAML_CPP_LIB}"
                                                 INTERFACE_INCLUDE_DIRECTORIES "${_plv_yaml_inc}")
  set_property(TARGET plv::yaml_cpp PROPERTY INTERFACE_LINK_OPTIONS "LINKER:-rpath-link,${_plv_yaml_libdir}")
  message(STATUS "yaml-cpp (cross): headers ${PLV_YAML_CPP_HEADERS}, library ${PLV_YAML_CPP_LIB}")
  find_library(PLV_YAML_CPP_STATIC_LIB NAMES libyaml-cpp.a PATHS "${_plv_yaml_libdir}" NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
endif()
if(PLV_YAML_CPP_STATIC_LIB)
  add_library(plv::yaml_cpp_static STATIC IMPORTED GLOBAL)
  set_target_properties(plv::yaml_cpp_static PROPERTIES IMPORTED_LOCATION "${PLV_YAML_CPP_STATIC_LIB}"
                                                        INTERFACE_INCLUDE_DIRECTORIES "${_plv_yaml_inc}")
  set(PLV_YAML_CPP_STATIC TRUE)
endif()
