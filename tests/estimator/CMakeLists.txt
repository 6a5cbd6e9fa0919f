plv_add_test(test_estimator_math SOURCES test_so3.cpp test_chi2.cpp test_dense_kernels.cpp LIBS plv::estimator plv::sim_core plv_test_math)
# The update tests' 8-clone MsckfUpdate, instantiated once for both test programs (msckf_update_8.hpp).
add_library(plv_test_update8 STATIC msckf_update_8.cpp)
target_link_libraries(plv_test_update8 PUBLIC plv::estimator)
plv_set_warnings(plv_test_update8)
plv_add_test(test_estimator_models SOURCES test_point_model.cpp test_propagator.cpp test_triangulation.cpp test_msckf_update.cpp
             LIBS plv_test_update8 plv_test_math)
plv_add_test(test_estimator_filter SOURCES test_filter.cpp LIBS plv::filter plv::sim_core plv_test_math)
plv_add_test(test_estimator_no_alloc SOURCES test_no_alloc.cpp LIBS plv::filter plv::sim_core plv::alloc_counter)
plv_add_test(test_estimator_lines SOURCES test_line_model.cpp test_line_triangulation.cpp test_line_update.cpp
             LIBS plv_test_update8 plv_test_math)
plv_add_test(test_estimator_observability SOURCES test_observability.cpp LIBS plv::estimator)
plv_add_test(test_estimator_zupt SOURCES test_zupt.cpp LIBS plv::filter plv_test_math)
