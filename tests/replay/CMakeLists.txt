# The replay (apps/common's plv_app_replay over the VIO engine of core/vio) on the real EuRoC clips; skips
# when they are absent.
if(NOT TARGET plv_app_replay)
  return()
endif()
plv_add_test(test_replay SOURCES test_replay.cpp LIBS plv_app_replay)
target_compile_definitions(test_replay PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
# The threaded runtime with the real engine against run_sequential; counts estimator-thread allocations.
plv_add_test(test_vio_pipeline SOURCES test_vio_pipeline.cpp LIBS plv_app_replay plv::alloc_counter TIMEOUT 300
             LABELS threads)
target_compile_definitions(test_vio_pipeline PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
# The engine's health wiring and its outputs: clean clips ok, frozen camera, forced divergence, tiny images;
# runs plv_replay for the exit status and the files. Not in cross builds (nor test_load_checks below): the
# test, itself under qemu-aarch64, starts plv_replay with std::system, and the build machines have no
# binfmt_misc to run an aarch64 child.
if(TARGET plv_replay AND NOT CMAKE_CROSSCOMPILING)
  plv_add_test(test_replay_health SOURCES test_replay_health.cpp LIBS plv_app_replay plv::alloc_counter TIMEOUT 600
               LABELS threads)
  target_compile_definitions(test_replay_health PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc"
                                                        PLV_REPLAY_EXE="$<TARGET_FILE:plv_replay>")
  add_dependencies(test_replay_health plv_replay)
endif()
if(TARGET plv_render_core)
  plv_add_test(test_replay_rendered SOURCES test_rendered.cpp LIBS plv_app_replay plv::render)
  # Issue 14: --init dynamic on rendered sequences in full motion from the first frame (two shapes, two seeds).
  plv_add_test(test_rendered_dynamic_start SOURCES test_rendered_dynamic_start.cpp LIBS plv_app_replay plv::render
               TIMEOUT 300)
endif()
# core/vio's interface (engine refusals, filter_config, variants) and apps/common's calibration conversion.
plv_add_test(test_vio_library SOURCES test_vio_library.cpp LIBS plv_app_replay)
# plv_replay's summary.json writer (nlohmann-json): keys, escaping, nulls.
plv_add_test(test_summary_json SOURCES test_summary_json.cpp LIBS plv_app_replay)
# COMMAND names the targets (not $<TARGET_FILE:...>) so that cross builds run them under the emulator.
# The programs' command lines (CLI11 through plv::cli) refuse bad values and unknown options: the parser's
# own error ("Run 'PROGRAM --help' for the options.", exit status 2), not a later failure (the folder given
# is no ASL sequence, so an accepted command line would fail too, with another message).
if(TARGET plv_replay AND TARGET plv_latency)
  set(_cli_cases "max_frames_text\;--max-frames\;abc" "max_frames_negative\;--max-frames\;-1"
                 "unknown_variant\;--variant\;plv-ekf" "unknown_init\;--init\;vicon" "unknown_option\;--bogus")
  foreach(_app plv_replay plv_latency)
    foreach(_case IN LISTS _cli_cases)
      list(POP_FRONT _case _name)
      add_test(NAME ${_app}_cli_refuses_${_name} COMMAND ${_app} --dataset ${CMAKE_CURRENT_SOURCE_DIR} ${_case})
      set_tests_properties(${_app}_cli_refuses_${_name} PROPERTIES PASS_REGULAR_EXPRESSION "Run '${_app} --help' for the options")
    endforeach()
  endforeach()
  add_test(NAME plv_latency_cli_refuses_rate_zero COMMAND plv_latency --dataset ${CMAKE_CURRENT_SOURCE_DIR} --rate-hz 0)
  set_tests_properties(plv_latency_cli_refuses_rate_zero PROPERTIES PASS_REGULAR_EXPRESSION "Run 'plv_latency --help' for the options")
  add_test(NAME plv_replay_cli_help COMMAND plv_replay --help)
  set_tests_properties(plv_replay_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "--max-frames.*=0")
  # --start is plv_replay's; --init defaults to auto in both (gt is never the default).
  set(_start_cases "start_negative\;--start\;-1" "start_text\;--start\;abc")
  foreach(_case IN LISTS _start_cases)
    list(POP_FRONT _case _name)
    add_test(NAME plv_replay_cli_refuses_${_name} COMMAND plv_replay --dataset ${CMAKE_CURRENT_SOURCE_DIR} ${_case})
    set_tests_properties(plv_replay_cli_refuses_${_name} PROPERTIES PASS_REGULAR_EXPRESSION "Run 'plv_replay --help' for the options")
  endforeach()
  add_test(NAME plv_replay_cli_help_init_auto COMMAND plv_replay --help)
  set_tests_properties(plv_replay_cli_help_init_auto PROPERTIES PASS_REGULAR_EXPRESSION "--init.*=auto")
endif()
# Issue 13: 30 s of IMU before the first frame (sequential and threaded) on the real engine.
plv_add_test(test_late_camera_replay SOURCES test_late_camera_replay.cpp LIBS plv_app_replay plv::alloc_counter
             TIMEOUT 300 LABELS threads)
target_compile_definitions(test_late_camera_replay PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")

# Issue 13: load-time stream and calibration checks, the load step and plv_replay as a process, on cases
# built from the shared clips in per-test temporary folders.
if(TARGET plv_replay AND NOT CMAKE_CROSSCOMPILING)
  plv_add_test(test_load_checks SOURCES test_load_checks.cpp LIBS plv_app_replay TIMEOUT 300)
  target_compile_definitions(test_load_checks PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc"
                                                      PLV_REPLAY_BIN="$<TARGET_FILE:plv_replay>")
  add_dependencies(test_load_checks plv_replay)
endif()
# Issue 14: reset and re-initialization on a lost verdict (forced trigger, corrupted IMU) on the MH_05 clip.
plv_add_test(test_recovery SOURCES test_recovery.cpp LIBS plv_app_replay TIMEOUT 600)
target_compile_definitions(test_recovery PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")
# Issue 14: --init dynamic from starts in motion on MH_05 (--start), --init auto on V1_01 = static.
# COST: its two MH_05 starts took ~75 and ~120 s wall under qemu-aarch64 on a loaded 2-core machine.
plv_add_test(test_dynamic_start SOURCES test_dynamic_start.cpp LIBS plv_app_replay TIMEOUT 600 COST 100)
target_compile_definitions(test_dynamic_start PRIVATE PLV_EUROC_DIR="${PLV_SHARED_DIR}/data/euroc")

# Issue 15: the same replay on x86-64 and aarch64 (cross builds only; docs/replay.md "Across
# architectures"): the host build's plv_replay and plv_render (PLV_HOST_BUILD_DIR; ./plv.sh test builds
# the host preset first) against this build's plv_replay under the emulator, on a rendered sequence
# and the first frames of MH_05; skips (77) without the host binaries. The aarch64 preset builds no
# programs (PLV_BUILD_APPS=OFF), so the test builds its own plv_replay from apps/replay's source then.
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(PLV_HOST_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/host" CACHE PATH
      "host build holding apps/plv_replay and apps/plv_render for the cross-architecture replay test")
  if(TARGET plv_replay)
    set(_cross_replay plv_replay)
  else()
    add_executable(plv_replay_cross_arch ${PROJECT_SOURCE_DIR}/apps/replay/plv_replay.cpp)
    target_link_libraries(plv_replay_cross_arch PRIVATE plv_app_replay plv::cli)
    plv_set_warnings(plv_replay_cross_arch)
    set(_cross_replay plv_replay_cross_arch)
  endif()
  # Tolerance 1 cm / 0.1 deg (see docs/replay.md for what differs and the differences seen); 6 s
  # rendered (120 frames) and 60 MH_05 frames keep the emulated run short.
  add_test(NAME replay_cross_arch
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cross_arch_replay.sh ${PLV_HOST_BUILD_DIR}
                   ${PLV_SHARED_DIR}/data/euroc 0.01 0.1 6 60 -- ${CMAKE_CROSSCOMPILING_EMULATOR}
                   $<TARGET_FILE:${_cross_replay}>)
  set_tests_properties(replay_cross_arch PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS qemu COST 30)
endif()
