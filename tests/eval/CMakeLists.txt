plv_add_test(test_eval SOURCES test_alignment.cpp test_metrics.cpp test_tum_io.cpp LIBS plv::eval)
