# plv_live example: a V4L2 camera and the PLV IMU-over-CAN protocol (docs/drivers.md, "plv_live").
camera:
  device: /dev/video0
  width: 752          # must match the calibration's resolution
  height: 480
  fps: 20
  format: auto        # GREY, then Y10, then YUYV
  exposure_us: 5000   # used when the device has no V4L2_CID_EXPOSURE_ABSOLUTE
  # controls: Gain=16; Exposure Time, Absolute=50   # V4L2 controls by name (integer or menu item), set at open
  # Kalibr/EuRoC cam0 sensor.yaml: intrinsics, distortion, T_BS = camera to IMU. Needed by the estimator
  # (not by --record-only); copied into a recording.
  calibration: ../shared/data/euroc/V1_01_easy_clip/mav0/cam0/sensor.yaml
imu:
  type: can           # can | adis16448
  interface: can0
  fd: false
  base_id: 0x100
  # type: adis16448
  # spi_device: /dev/spidev0.0
  # spi_speed_hz: 1000000
  # rate_hz: 200
  # Kalibr/EuRoC imu0 sensor.yaml: noise densities and random walks; its T_BS must be the identity.
  calibration: ../shared/data/euroc/V1_01_easy_clip/mav0/imu0/sensor.yaml
record:
  # path: /tmp/plv_run   # or --record DIR: an ASL folder that plv_replay replays to the same trajectory
run:
  duration_s: 10
  variant: plv-iekf     # plv-iekf | pl-iekf | iekf | plv-msckf | pl-msckf | msckf
  rate_hz: 200          # estimator loop
  out: plv_live_out     # poses.tum, trajectory.tum, latency.csv, summary.json
