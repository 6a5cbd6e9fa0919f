# CLI11 (Debian libcli11-dev, header-only) as target plv_cli11, for the programs' command lines.
# Host: the package's own config (target CLI11::CLI11). Cross build: the headers are architecture
# independent, but CLI11's config points at /usr/include, which must not be on a cross compiler's
# include path (the host's C library headers live there); so the build tree gets an include folder
# holding only a link to /usr/include/CLI.
include_guard(GLOBAL)
if(NOT CMAKE_CROSSCOMPILING)
  find_package(CLI11 2.1 CONFIG REQUIRED)
  add_library(plv_cli11 INTERFACE)
  target_link_libraries(plv_cli11 INTERFACE CLI11::CLI11)
else()
  find_path(PLV_CLI11_HOST_INCLUDE CLI/CLI.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT PLV_CLI11_HOST_INCLUDE)
    message(FATAL_ERROR "CLI11 headers not found in /usr/include/CLI (Debian package libcli11-dev)")
  endif()
  set(_plv_cli11_dir ${CMAKE_BINARY_DIR}/_deps/cli11/include)
  file(MAKE_DIRECTORY ${_plv_cli11_dir})
  file(CREATE_LINK ${PLV_CLI11_HOST_INCLUDE}/CLI ${_plv_cli11_dir}/CLI SYMBOLIC)
  add_library(plv_cli11 INTERFACE)
  target_include_directories(plv_cli11 SYSTEM INTERFACE ${_plv_cli11_dir})
endif()
