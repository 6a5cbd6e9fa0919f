# Cross build for 64-bit ARM Linux with Debian's GNU cross toolchain (g++-aarch64-linux-gnu, GCC 12).
# The CI's aarch64 preset uses aarch64-linux-gnu-clang.cmake (same libraries, Clang 14): see docs/deploy.md.
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-linux-gnu-env.cmake)
