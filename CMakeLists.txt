cmake_minimum_required(VERSION 3.22)
project(plv VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PLV_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)
option(PLV_BUILD_APPS "Build the command-line programs" ON)
option(PLV_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
set(PLV_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined or thread")
set(PLV_NO_SANITIZE "" CACHE STRING "Comma-separated checks left out of PLV_SANITIZE's groups (-fno-sanitize=)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Warnings are errors in the project's own code; third-party headers are included as SYSTEM.
set(PLV_WARNING_FLAGS
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
    -Werror)
function(plv_set_warnings target)
  target_compile_options(${target} PRIVATE ${PLV_WARNING_FLAGS})
  set_property(GLOBAL APPEND PROPERTY PLV_PROJECT_TARGETS ${target})  # for plv_apply_pch (cmake/pch.cmake)
endfunction()

if(PLV_NATIVE AND NOT CMAKE_CROSSCOMPILING)
  add_compile_options(-march=native)
  # GCC 12.0-12.2 (Debian 12 has 12.2) false positive in its own AVX-512 headers (fixed in 12.3):
  # "'__Y' may be used uninitialized" in avx512fintrin.h, reached through Eigen's GEMM kernels on
  # AVX-512 machines, which -Werror turns into a build failure.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# Linker: LLVM's lld (Debian package lld) when it is installed. It links the test programs in about a
# quarter of GNU ld's CPU time (a 24 MB ASan+UBSan test program: 1.4 -> 0.4 CPU-s) and ~170 programs are
# linked per CI run. Code generation is the compiler's: the same machine code, laid out by another linker.
# Used where the compiler can link with it (checked: the GNU cross compiler, preset aarch64-gcc, looks
# for a target-prefixed linker and cannot).
option(PLV_LLD "Link with lld where it is installed (else the compiler's default linker)" ON)
if(PLV_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld PLV_LINKS_WITH_LLD)
  if(PLV_LINKS_WITH_LLD)
    add_link_options(-fuse-ld=lld)
  else()
    message(STATUS "lld not usable with ${CMAKE_CXX_COMPILER} (package lld): the compiler's default linker")
  endif()
endif()

if(PLV_SANITIZE)
  add_compile_options(-fsanitize=${PLV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PLV_SANITIZE})
  # Checks of a group (e.g. undefined) that a preset leaves out, each for a reason in its description.
  if(PLV_NO_SANITIZE)
    add_compile_options(-fno-sanitize=${PLV_NO_SANITIZE})
    add_link_options(-fno-sanitize=${PLV_NO_SANITIZE})
  endif()
  # One spelling for the code whatever the compiler (GCC defines __SANITIZE_ADDRESS__, Clang has
  # __has_feature(address_sanitizer)): PLV_SANITIZE_ADDRESS / PLV_SANITIZE_THREAD.
  if(PLV_SANITIZE MATCHES "address")
    add_compile_definitions(PLV_SANITIZE_ADDRESS=1)
  endif()
  if(PLV_SANITIZE MATCHES "thread")
    add_compile_definitions(PLV_SANITIZE_THREAD=1)
  endif()
endif()

# Eigen is header-only: the host's headers serve the cross build too.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# yaml-cpp: plv::yaml_cpp on host and cross builds (see the module).
include(${PROJECT_SOURCE_DIR}/cmake/yaml_cpp.cmake)

# The shared data (EuRoC clips, read in place, never copied): next to the repository by default; a
# worktree elsewhere points it at the real folder (-DPLV_SHARED_DIR=/work/shared).
set(PLV_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared data folder (data/euroc/...)")

if(PLV_BUILD_TESTS)
  enable_testing()
# GoogleTest: the host uses Debian's installed libgtest; a cross build compiles the sources that
  # Debian's googletest package ships in /usr/src/googletest with the cross compiler.
  if(CMAKE_CROSSCOMPILING)
    set(PLV_GTEST_SRC /usr/src/googletest CACHE PATH "GoogleTest sources for cross builds")
    if(NOT EXISTS ${PLV_GTEST_SRC}/CMakeLists.txt)
      message(FATAL_ERROR "Cross build needs GoogleTest sources at ${PLV_GTEST_SRC} (Debian package googletest)")
    endif()
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    add_subdirectory(${PLV_GTEST_SRC} ${CMAKE_BINARY_DIR}/_deps/googletest EXCLUDE_FROM_ALL)
    # GoogleTest >= 1.11 defines these aliases itself (Debian 12 ships 1.12); older sources do not.
    if(NOT TARGET GTest::gtest)
      add_library(GTest::gtest ALIAS gtest)
    endif()
    if(NOT TARGET GTest::gtest_main)
      add_library(GTest::gtest_main ALIAS gtest_main)
    endif()
  else()
    find_package(GTest REQUIRED)
  endif()
  include(GoogleTest)
  
  # plv_add_test(NAME SOURCES... LIBS ... [TIMEOUT s] [COST s] [LABELS l...] [RESOURCE_LOCK r...]): one
  # GoogleTest executable, registered test by test. Label "threads" marks the tests the ThreadSanitizer
  # preset runs.
  # RESOURCE_LOCK: ctest never runs two tests holding the same lock at once (others run beside them).
  # Lock "both_cores" is held by the tests that keep both cores busy (the QEMU guests' multi-threaded TCG)
  # and by the tests whose sources are paced on the monotonic clock and that assert a live policy's
  # outcome (drop-newest must not drop while the consumer keeps up): beside a QEMU guest their threads
  # starve for longer than the rings' slack and they fail for a reason outside the code under test.
  # (Not RUN_SERIAL: a serial test waits for every running test, e.g. a 3-minute one under ASan.)
  # COST: the longest test's run time in the slowest preset, in seconds (ctest's COST property). With
  # no timing history (a fresh clone, i.e. CI) ctest -j runs tests in descending COST, so a test that
  # takes minutes under the sanitizers or the emulator starts first and overlaps the short ones instead
  # of running alone at the end; afterwards ctest's own measured costs (Testing/Temporary) take over.
  function(plv_add_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;LIBS;LABELS;RESOURCE_LOCK" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    set_target_properties(${name} PROPERTIES PLV_IS_TEST ON)  # the tests' precompiled header (cmake/pch.cmake)
    plv_set_warnings(${name})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    # Shared test helpers: #include "common/temp_dir.hpp" (one fresh folder per test).
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    if(CMAKE_CROSSCOMPILING_EMULATOR)
      # Tests that are statistics of the algorithm rather than checks of the platform (long Monte-Carlo
      # studies) skip themselves under the emulator; see tests/sim/test_consistency.cpp.
      target_compile_definitions(${name} PRIVATE PLV_UNDER_EMULATOR=1)
    endif()
    if(NOT ARG_TIMEOUT)
      set(ARG_TIMEOUT 600)
    endif()
    set(_props TIMEOUT ${ARG_TIMEOUT})
    if(ARG_LABELS)
      list(APPEND _props LABELS "${ARG_LABELS}")
    endif()
    if(ARG_COST)
      list(APPEND _props COST ${ARG_COST})
    endif()
    if(ARG_RESOURCE_LOCK)
      list(APPEND _props RESOURCE_LOCK "${ARG_RESOURCE_LOCK}")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES ${_props})
  endfunction()
endif()

# Precompiled headers (Eigen, GoogleTest): defined here, applied to the targets at the end.
include(${PROJECT_SOURCE_DIR}/cmake/pch.cmake)

add_subdirectory(core)
add_subdirectory(platform)
add_subdirectory(drivers)
if(PLV_BUILD_APPS)
  add_subdirectory(apps)
  # Install rules, CPack and the bundle test (docs/deploy.md).
  add_subdirectory(packaging)
elseif(PLV_BUILD_TESTS AND PLV_HAVE_EUROC_REPLAY)
  # Without the programs (the sanitizer presets) the libraries of apps/common and apps/live are still
  # built where the VIO engine and the replay sources are (host), so that the VIO pipeline tests
  # (tests/replay, tests/live) run under ASan+UBSan and ThreadSanitizer too.
  set(PLV_APPS_LIBRARIES_ONLY ON)
  add_subdirectory(apps)
endif()
if(PLV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
plv_apply_pch()
