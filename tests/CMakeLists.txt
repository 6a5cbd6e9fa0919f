# One folder per test area, each with its own CMakeLists.txt (tests/<area>/CMakeLists.txt). The list
# is explicit: a new area adds its own add_subdirectory line (order: the core areas first, then the
# rest alphabetically, as ctest lists them).
# Shared helpers of the test programs (libraries, no tests of their own).
add_subdirectory(common)
add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(platform)
add_subdirectory(drivers)
add_subdirectory(apps)
add_subdirectory(eval)
add_subdirectory(frontend)
add_subdirectory(health)
add_subdirectory(init)
add_subdirectory(live)
add_subdirectory(render)
add_subdirectory(replay)
