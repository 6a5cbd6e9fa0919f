# The deploy bundle (docs/deploy.md): `cmake --install` rules for the programs a board runs, their example
# configuration, the bundle's README and systemd unit, and CPack (TGZ) for the tarball
# plv-<version>-Linux-<processor>.tar.gz. `./plv.sh bundle` builds target plv_bundle of the aarch64 preset
# and runs cpack. Paths below are relative to the install prefix (GNUInstallDirs), so the tarball unpacks
# anywhere; the unit and the README assume /opt/plv.
include(GNUInstallDirs)

# The programs, each where this build has it: plv_replay and plv_latency need the EuRoC replay sources
# (apps/common's plv_app_replay), which a cross build has only once drivers/euroc decodes PNGs itself.
set(PLV_BUNDLE_PROGRAMS "")
foreach(_prog plv_live plv_can_imu_sender platform_check plv_replay plv_latency)
  if(TARGET ${_prog})
    list(APPEND PLV_BUNDLE_PROGRAMS ${_prog})
  endif()
endforeach()
install(TARGETS ${PLV_BUNDLE_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
message(STATUS "packaging: the bundle installs ${PLV_BUNDLE_PROGRAMS}")

# What `./plv.sh bundle` builds: the installed programs and nothing else (no tests).
add_custom_target(plv_bundle)
add_dependencies(plv_bundle ${PLV_BUNDLE_PROGRAMS})

# The example configuration: plv_live's YAML names the two sensor.yaml files relative to the install
# prefix, the working directory of the service (plv-live.service: WorkingDirectory).
set(PLV_BUNDLE_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/plv/config)
install(FILES config/plv_live.yaml config/cam0_sensor.yaml config/imu0_sensor.yaml
        DESTINATION ${PLV_BUNDLE_CONFIG_DIR})
install(FILES plv-live.service DESTINATION ${CMAKE_INSTALL_DATADIR}/plv/systemd)
install(FILES README.bundle.md DESTINATION . RENAME README.md)

# CPack: one tarball with a top-level folder of the same name.
set(CPACK_GENERATOR TGZ)
set(CPACK_PACKAGE_NAME plv)
set(CPACK_PACKAGE_VENDOR "PLV")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "PLV visual-inertial odometry: the programs a robot board runs")
set(CPACK_PACKAGE_FILE_NAME plv-${PROJECT_VERSION}-${CMAKE_SYSTEM_NAME}-${CMAKE_SYSTEM_PROCESSOR})
set(CPACK_INCLUDE_TOPLEVEL_DIRECTORY ON)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/package)
set(CPACK_STRIP_FILES ON)
include(CPack)

# The bundle's runtime packages, derived from the installed binaries' NEEDED entries (needed_packages.sh),
# against the README's list: only for the aarch64 cross build, whose README it is.
if(PLV_BUILD_TESTS AND CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  string(JOIN " " _plv_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  add_test(NAME bundle_packages
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bundle.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/README.bundle.md "${_plv_emulator}" ${PLV_CROSS_ROOT}/lib
                   ${PLV_CROSS_MULTIARCH_LIBDIR})
  set_tests_properties(bundle_packages PROPERTIES LABELS bundle TIMEOUT 120)
endif()
