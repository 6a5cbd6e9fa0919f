# The programs' command lines and JSON files (apps/): the shared parser helper plv::cli, plv_render's
# parser in-process, plv_sim's summary.json, and every program run as a process, with --help and bad
# arguments and with small good runs. Only where the programs are built (PLV_BUILD_APPS) and run natively:
# under qemu-aarch64 a test cannot spawn another aarch64 program (no binfmt_misc on the build machines),
# so the aarch64 preset, which builds the programs for its bundle, leaves these to the host preset.
if(NOT PLV_BUILD_APPS OR NOT TARGET plv_cli OR CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
plv_add_test(test_cli SOURCES test_cli.cpp LIBS plv::cli TIMEOUT 120)
if(TARGET plv_render_cli)
  plv_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS plv_render_cli TIMEOUT 60)
endif()
if(TARGET plv_sim_summary)
  plv_add_test(test_sim_summary SOURCES test_sim_summary.cpp LIBS plv_sim_summary nlohmann_json::nlohmann_json
               TIMEOUT 60)
endif()

# The programs as processes; their paths as PLV_APP_<NAME> (program_paths.hpp).
plv_add_test(test_command_lines SOURCES test_command_lines.cpp run_program.cpp TIMEOUT 120)
plv_add_test(test_programs_run SOURCES test_programs_run.cpp run_program.cpp LIBS nlohmann_json::nlohmann_json
             TIMEOUT 300)
foreach(_prog plv_render plv_sim plv_eval_app plv_frontend_bench plv_can_imu_sender platform_check plv_replay plv_latency
              plv_live)
  if(TARGET ${_prog})
    string(REPLACE "_app" "" _name ${_prog})
    string(TOUPPER ${_name} _upper)
    foreach(_test test_command_lines test_programs_run)
      target_compile_definitions(${_test} PRIVATE PLV_APP_${_upper}="$<TARGET_FILE:${_prog}>")
      add_dependencies(${_test} ${_prog})
    endforeach()
  endif()
endforeach()
