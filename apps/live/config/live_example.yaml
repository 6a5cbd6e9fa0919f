# plv_live example: a V4L2 camera and the PLV IMU-over-CAN protocol (docs/drivers.md).
camera:
  device: /dev/video0
  width: 640
  height: 480
  fps: 20
  format: auto        # GREY, then Y10, then YUYV
  exposure_us: 5000   # used when the device has no V4L2_CID_EXPOSURE_ABSOLUTE
  # calibration: ../shared/data/euroc/V1_01_easy_clip/mav0/cam0/sensor.yaml
imu:
  type: can           # can | adis16448
  interface: can0
  fd: false
  base_id: 0x100
  # type: adis16448
  # spi_device: /dev/spidev0.0
  # spi_speed_hz: 1000000
  # rate_hz: 200
run:
  duration_s: 10
