plv_add_test(test_init SOURCES test_static_init.cpp test_standstill.cpp LIBS plv::init)
