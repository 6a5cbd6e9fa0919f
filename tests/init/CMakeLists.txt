plv_add_test(test_init SOURCES test_static_init.cpp test_standstill.cpp LIBS plv::init)
# COST (plv_add_test): the 8-seed DynamicInitForms studies under ASan+UBSan (~7 s each) and the every-frame tries
# of DynamicInitRefusals start first on a fresh clone; the allocation test ~10-15 s under ASan and qemu.
plv_add_test(test_init_dynamic SOURCES test_dynamic_init.cpp test_dynamic_init_refusals.cpp
             LIBS plv::init plv::sim_core plv_test_math COST 15)
plv_add_test(test_init_dynamic_no_alloc SOURCES test_dynamic_init_no_alloc.cpp
             LIBS plv::init plv::sim_core plv::alloc_counter COST 20)
# The cached window integration against the uncached one, bit for bit, and the refinement's camera Jacobians
# against central differences (milliseconds); uses the internal header.
plv_add_test(test_init_steps SOURCES test_dynamic_init_steps.cpp LIBS plv::init plv_test_math)
target_include_directories(test_init_steps PRIVATE ${PROJECT_SOURCE_DIR}/core/init/src)
