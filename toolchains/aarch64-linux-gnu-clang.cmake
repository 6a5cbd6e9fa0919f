# Cross build for 64-bit ARM Linux with Clang 14 (package clang-14), which targets aarch64 itself and
# takes the headers, libraries and start files of Debian's GNU cross toolchain (g++-aarch64-linux-gnu:
# /usr/lib/gcc-cross/aarch64-linux-gnu/12, /usr/aarch64-linux-gnu), so the programs need on the board
# exactly what the GCC build's need (glibc, libstdc++, libgcc). Linker: lld where installed (PLV_LLD in
# the top-level CMakeLists.txt), else the cross binutils' aarch64-linux-gnu-ld.
# Why Clang: it compiles the project's Eigen-heavy units in ~40% less CPU time than GCC 12 (docs/results.md,
# "CI"). The GCC toolchain file (aarch64-linux-gnu.cmake) builds the same sources.
set(CMAKE_C_COMPILER clang-14)
set(CMAKE_CXX_COMPILER clang++-14)
set(CMAKE_C_COMPILER_TARGET aarch64-linux-gnu)
set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-linux-gnu-env.cmake)
