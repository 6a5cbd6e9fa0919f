# The aarch64 Linux target, whichever compiler builds for it: included by aarch64-linux-gnu.cmake (GCC)
# and aarch64-linux-gnu-clang.cmake (Clang), which set the compilers first. Both use the libraries of
# Debian's GNU cross toolchain (g++-aarch64-linux-gnu: glibc, libstdc++, libgcc) and its binutils.
# Tests run on the build machine under qemu-user (package qemu-user), see CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(PLV_CROSS_TRIPLE aarch64-linux-gnu)

# Target libraries live in the cross toolchain's tree (/usr/aarch64-linux-gnu: libc, libstdc++) and,
# if Debian multiarch arm64 packages are installed, in /usr/lib/aarch64-linux-gnu.
set(PLV_CROSS_ROOT /usr/${PLV_CROSS_TRIPLE})
set(PLV_CROSS_MULTIARCH_LIBDIR /usr/lib/${PLV_CROSS_TRIPLE} CACHE PATH
    "Debian multiarch arm64 libraries (link them by explicit path: they ship no CMake/pkg-config files)")

# Only the cross root is searched for target libraries, headers and packages; programs come from
# the host. So find_package(OpenCV) does NOT pick up the x86_64 OpenCVConfig.cmake from
# /usr/lib/x86_64-linux-gnu/cmake: arm64 OpenCV must be linked by explicit path.
set(CMAKE_FIND_ROOT_PATH ${PLV_CROSS_ROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Exception: Eigen is header-only and architecture independent, so the host's package config serves
# the cross build. An explicit <Pkg>_DIR is used as given, without re-rooting.
if(NOT DEFINED Eigen3_DIR AND EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
  set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 package config (header-only, host copy)")
endif()
# The same for nlohmann-json (header-only; the programs' summary.json writer).
if(NOT DEFINED nlohmann_json_DIR AND EXISTS /usr/share/cmake/nlohmann_json/nlohmann_jsonConfig.cmake)
  set(nlohmann_json_DIR /usr/share/cmake/nlohmann_json CACHE PATH "nlohmann-json package config (header-only, host copy)")
endif()

# pkg-config must not hand out the host's x86_64 .pc files either.
set(ENV{PKG_CONFIG_LIBDIR} "${PLV_CROSS_MULTIARCH_LIBDIR}/pkgconfig:/usr/share/pkgconfig")

# Run target programs (try_run, gtest_discover_tests, ctest) under qemu-user. binfmt_misc is not
# mounted on the build machines, so the emulator is named explicitly. LD_LIBRARY_PATH is required:
# with plain "-L /usr/aarch64-linux-gnu" and Debian's multiarch libc6:arm64 installed, the guest mixes
# two loaders/libcs and hangs in the first pthread_create.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-aarch64;-L;${PLV_CROSS_ROOT};-E;LD_LIBRARY_PATH=${PLV_CROSS_ROOT}/lib:${PLV_CROSS_MULTIARCH_LIBDIR})
