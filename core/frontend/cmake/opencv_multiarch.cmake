# OpenCV for cross builds from Debian multiarch packages (./plv.sh setup installs the arm64 subset:
# libopencv-{core,imgproc,video}-dev:arm64 and the libopencv-{features2d,calib3d}406:arm64 runtimes).
# They ship no OpenCVConfig.cmake or opencv4.pc for the target, and find_package(OpenCV) would pick
# the build machine's x86_64 config, so each library is imported by explicit path as a target named
# like OpenCV's own (opencv_core, ...): the same target_link_libraries lines serve host and cross
# builds. Headers: /usr/include/opencv4 is shared by all architectures (Multi-Arch: same packages
# must ship identical files); the one architecture-specific header, cvconfig.h, is in
# /usr/include/<triple>/opencv4, which comes first.
#
# plv_import_multiarch_opencv(RESULT_VAR module...) sets RESULT_VAR to TRUE when every module was
# found (and imported), otherwise FALSE with a message naming the missing files.
function(plv_import_multiarch_opencv result_var)
  set(_libdir "${PLV_CROSS_MULTIARCH_LIBDIR}")
  if(NOT _libdir)
    set(_libdir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  endif()
  get_filename_component(_triple "${_libdir}" NAME)
  set(_inc_arch "/usr/include/${_triple}/opencv4")
  set(_inc "/usr/include/opencv4")
  set(_missing "")
  if(NOT EXISTS "${_inc}/opencv2/core.hpp")
    list(APPEND _missing "${_inc}/opencv2/core.hpp")
  endif()
  if(NOT EXISTS "${_inc_arch}/opencv2/cvconfig.h")
    list(APPEND _missing "${_inc_arch}/opencv2/cvconfig.h")
  endif()
  foreach(_m IN LISTS ARGN)
    if(TARGET opencv_${_m})
      continue()
    endif()
    # The -dev packages give libopencv_X.so; the runtime-only ones (features2d, calib3d) only the
    # versioned file. NO_CMAKE_FIND_ROOT_PATH: the toolchain roots searches at the cross toolchain's
    # tree, which does not hold the multiarch libraries.
    find_library(PLV_OPENCV_${_m}_LIB NAMES opencv_${_m} libopencv_${_m}.so.406 PATHS "${_libdir}"
                 NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
    if(NOT PLV_OPENCV_${_m}_LIB)
      list(APPEND _missing "${_libdir}/libopencv_${_m}.so[.406]")
      continue()
    endif()
    add_library(opencv_${_m} SHARED IMPORTED GLOBAL)
    set_target_properties(opencv_${_m} PROPERTIES IMPORTED_LOCATION "${PLV_OPENCV_${_m}_LIB}"
                                                  INTERFACE_INCLUDE_DIRECTORIES "${_inc_arch};${_inc}")
    # The multiarch libraries' own dependencies (libtbb, libz, ...) are found at link time in the
    # same folder; -rpath-link lets the cross linker resolve them there.
    set_property(TARGET opencv_${_m} PROPERTY INTERFACE_LINK_OPTIONS "LINKER:-rpath-link,${_libdir}")
  endforeach()
  if(_missing)
    string(REPLACE ";" ", " _missing "${_missing}")
    message(STATUS "OpenCV (multiarch ${_triple}): missing ${_missing} (./plv.sh setup installs them)")
    set(${result_var} FALSE PARENT_SCOPE)
  else()
    string(REPLACE ";" " " _mods "${ARGN}")
    message(STATUS "OpenCV (multiarch ${_triple}): ${_mods} from ${_libdir}")
    set(${result_var} TRUE PARENT_SCOPE)
  endif()
endfunction()
