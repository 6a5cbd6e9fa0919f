plv_add_test(test_init SOURCES test_static_init.cpp test_standstill.cpp LIBS plv::init)
# COST (plv_add_test): DynamicInitRefusals.RefusedWhileStaticThenInitializesOnALaterWindow tries the
# initializer at every frame like the engine, ~30 failing tries of the whole window: 2.5 s on the host,
# ~118 s under ASan+UBSan (host-debug: Clang -O2) and ~105 s under qemu-aarch64; the allocation test ~14-20 s.
plv_add_test(test_init_dynamic SOURCES test_dynamic_init.cpp test_dynamic_init_refusals.cpp
             LIBS plv::init plv::sim_core plv_test_math COST 130)
plv_add_test(test_init_dynamic_no_alloc SOURCES test_dynamic_init_no_alloc.cpp
             LIBS plv::init plv::sim_core plv::alloc_counter COST 20)
# The cached window integration against the uncached one, bit for bit, and the refinement's camera Jacobians
# against central differences (milliseconds); uses the internal header.
plv_add_test(test_init_steps SOURCES test_dynamic_init_steps.cpp LIBS plv::init plv_test_math)
target_include_directories(test_init_steps PRIVATE ${PROJECT_SOURCE_DIR}/core/init/src)
