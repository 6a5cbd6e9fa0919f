# IMU over SocketCAN: the wire protocol (pure functions) and the CAN_RAW source.
add_library(plv_can_imu STATIC
  src/can_imu_protocol.cpp
  src/can_imu_source.cpp
  src/can_sender.cpp
)
add_library(plv::can_imu ALIAS plv_can_imu)
target_include_directories(plv_can_imu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_can_imu PUBLIC plv::platform plv::drivers_common)
plv_set_warnings(plv_can_imu)
