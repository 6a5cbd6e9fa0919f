# plv_can_imu_sender: feeds a CAN bus with the PLV IMU protocol from an ASL imu0/data.csv.
add_executable(plv_can_imu_sender plv_can_imu_sender.cpp)
plv_set_warnings(plv_can_imu_sender)
target_link_libraries(plv_can_imu_sender PRIVATE plv::can_imu plv::cli)
set_target_properties(plv_can_imu_sender PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
