# Precompiled headers: Eigen (and GoogleTest in the tests) parsed once per build instead of once per
# translation unit.
#
# Why: on the 2-core CI machine parsing is a large share of the build. `#include <Eigen/Core>` and
# `<Eigen/Geometry>` alone take about 2 s of CPU per translation unit at -O3 (more under the sanitizers),
# <gtest/gtest.h> about 1.4 s, and each preset compiles ~300 units that include them. With the
# precompiled header a light unit (core/health/src/finding.cpp) compiles in 0.6 s instead of 2.6 s.
#
# How: three donor targets build the headers once (plv_pch_eigen for the libraries and programs,
# plv_pch_test with GoogleTest for the tests, plv_pch_gtest for the tests without Eigen);
# plv_apply_pch() then makes every project target reuse one (REUSE_FROM): Eigen's if it links Eigen
# (directly or through a project library). Libraries that do not link Eigen (platform, drivers) get
# none, so they cannot use Eigen without including it.
# A target with its own architecture or floating-point options (the static QEMU guest programs'
# -march=x86-64, render/sim's -ffp-contract=off) keeps parsing its headers itself: GCC would reject the
# donor's header for it (-Winvalid-pch, an error under -Werror).
#
# The result is the same object code: a precompiled header is the parsed form of the same headers, with
# the same macros. PLV_PCH=OFF turns it off (e.g. to check that each file includes what it uses).
option(PLV_PCH "Precompiled headers for Eigen and GoogleTest (faster builds)" ON)

set(PLV_PCH_EIGEN_HEADERS <Eigen/Core> <Eigen/Geometry> <array> <cmath> <cstdint> <string> <vector>)

if(PLV_PCH)
  set(_pch_stub ${CMAKE_BINARY_DIR}/pch/pch_stub.cpp)
  file(WRITE ${_pch_stub} "// Donor of the precompiled headers (cmake/pch.cmake).\n")
  add_library(plv_pch_eigen STATIC ${_pch_stub})
  target_link_libraries(plv_pch_eigen PRIVATE Eigen3::Eigen)
  # The estimator's public definition (core/estimator/CMakeLists.txt): every Eigen user has it.
  target_compile_definitions(plv_pch_eigen PRIVATE EIGEN_MPL2_ONLY)
  # The project's warning flags too: -Wpedantic changes predefined macros (__cpp_runtime_arrays), and a
  # header built without it would not match the units that use it.
  target_compile_options(plv_pch_eigen PRIVATE ${PLV_WARNING_FLAGS})
  target_precompile_headers(plv_pch_eigen PRIVATE ${PLV_PCH_EIGEN_HEADERS})
  if(PLV_BUILD_TESTS)
    add_library(plv_pch_test STATIC ${_pch_stub})
    target_link_libraries(plv_pch_test PRIVATE Eigen3::Eigen GTest::gtest)
    target_compile_definitions(plv_pch_test PRIVATE EIGEN_MPL2_ONLY)
    target_compile_options(plv_pch_test PRIVATE ${PLV_WARNING_FLAGS})
    target_precompile_headers(plv_pch_test PRIVATE ${PLV_PCH_EIGEN_HEADERS} <gtest/gtest.h>)
    # Tests without Eigen (platform, drivers): GoogleTest only.
    add_library(plv_pch_gtest STATIC ${_pch_stub})
    target_link_libraries(plv_pch_gtest PRIVATE GTest::gtest)
    target_compile_options(plv_pch_gtest PRIVATE ${PLV_WARNING_FLAGS})
    target_precompile_headers(plv_pch_gtest PRIVATE <array> <cstdint> <string> <vector> <gtest/gtest.h>)
  endif()
endif()

# Every project target (plv_set_warnings registers them).
set_property(GLOBAL PROPERTY PLV_PROJECT_TARGETS "")

# _plv_links_eigen(TARGET OUT): whether TARGET links Eigen3::Eigen, directly or through project targets.
function(_plv_links_eigen target out)
  get_property(_known GLOBAL PROPERTY PLV_PCH_EIGEN_${target} SET)
  if(_known)
    get_property(_r GLOBAL PROPERTY PLV_PCH_EIGEN_${target})
    set(${out} ${_r} PARENT_SCOPE)
    return()
  endif()
  set_property(GLOBAL PROPERTY PLV_PCH_EIGEN_${target} OFF)  # cycle guard
  set(_r OFF)
  get_target_property(_type ${target} TYPE)
  set(_libs "")
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(_l ${target} LINK_LIBRARIES)
    if(_l)
      list(APPEND _libs ${_l})
    endif()
  endif()
  get_target_property(_il ${target} INTERFACE_LINK_LIBRARIES)
  if(_il)
    list(APPEND _libs ${_il})
  endif()
  foreach(_lib IN LISTS _libs)
    if(_lib STREQUAL "Eigen3::Eigen")
      set(_r ON)
      break()
    endif()
    if(TARGET ${_lib})
      get_target_property(_aliased ${_lib} ALIASED_TARGET)
      if(_aliased)
        set(_lib ${_aliased})
      endif()
      get_target_property(_imported ${_lib} IMPORTED)
      if(NOT _imported)
        _plv_links_eigen(${_lib} _sub)
        if(_sub)
          set(_r ON)
          break()
        endif()
      endif()
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY PLV_PCH_EIGEN_${target} ${_r})
  set(${out} ${_r} PARENT_SCOPE)
endfunction()

# plv_apply_pch(): call once, after every target is defined (end of the top-level CMakeLists.txt).
function(plv_apply_pch)
  if(NOT PLV_PCH)
    return()
  endif()
  get_property(_targets GLOBAL PROPERTY PLV_PROJECT_TARGETS)
  set(_n 0)
  foreach(_t IN LISTS _targets)
    # Options of the target's own (COMPILE_OPTIONS also holds the directory's, e.g. -march=native).
    get_target_property(_opts ${_t} COMPILE_OPTIONS)
    if(_opts MATCHES "-march=x86-64|-mtune=generic|-ffp-contract")
      continue()
    endif()
    get_target_property(_is_test ${_t} PLV_IS_TEST)
    _plv_links_eigen(${_t} _eigen)
    if(_is_test AND _eigen)
      target_precompile_headers(${_t} REUSE_FROM plv_pch_test)
    elseif(_is_test)
      target_precompile_headers(${_t} REUSE_FROM plv_pch_gtest)
    elseif(_eigen)
      target_precompile_headers(${_t} REUSE_FROM plv_pch_eigen)
    else()
      continue()
    endif()
    math(EXPR _n "${_n} + 1")
  endforeach()
  message(STATUS "Precompiled headers (PLV_PCH): reused by ${_n} targets")
endfunction()
