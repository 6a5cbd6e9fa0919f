# SPI: the transport interface, the spidev transport and the ADIS16448 IMU driver.
add_library(plv_spi_imu STATIC
  src/adis16448.cpp
  src/spidev_transport.cpp
)
add_library(plv::spi_imu ALIAS plv_spi_imu)
target_include_directories(plv_spi_imu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(plv_spi_imu PUBLIC plv::platform plv::drivers_common)
plv_set_warnings(plv_spi_imu)
