# Test helpers compiled once for every test program that uses them (the headers here, see each one).
add_library(plv_test_math STATIC jacobian_check.cpp ref_math.cpp)
target_link_libraries(plv_test_math PUBLIC plv::estimator GTest::gtest)
target_include_directories(plv_test_math PUBLIC ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(plv_test_math PROPERTIES PLV_IS_TEST ON)  # the tests' precompiled header (cmake/pch.cmake)
plv_set_warnings(plv_test_math)
