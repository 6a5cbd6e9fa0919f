plv_add_test(test_estimator_math SOURCES test_so3.cpp test_chi2.cpp LIBS plv::estimator)
plv_add_test(test_estimator_models SOURCES test_point_model.cpp test_propagator.cpp LIBS plv::estimator)
plv_add_test(test_estimator_filter SOURCES test_filter.cpp LIBS plv::estimator)
