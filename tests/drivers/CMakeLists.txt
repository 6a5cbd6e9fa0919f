# drivers/: protocol decoders (fuzz-style), driver logic against fakes and device models. The *_kernel
# tests need the real kernel's devices (vcan, vivid, spidev): on the host they skip themselves; the
# QEMU target (qemu/) runs them inside a guest.
plv_add_test(test_drivers_can SOURCES test_can_imu_protocol.cpp test_can_imu_source.cpp
             LIBS plv::can_imu TIMEOUT 120)
