plv_add_test(test_init SOURCES test_static_init.cpp test_standstill.cpp LIBS plv::init)
plv_add_test(test_init_dynamic SOURCES test_dynamic_init.cpp test_dynamic_init_refusals.cpp
             LIBS plv::init plv::sim_core plv_test_math)
plv_add_test(test_init_dynamic_no_alloc SOURCES test_dynamic_init_no_alloc.cpp
             LIBS plv::init plv::sim_core plv::alloc_counter)
