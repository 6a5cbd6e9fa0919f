# plv_live on the board: the bundle's example configuration (docs/deploy.md; every key: docs/drivers.md,
# "plv_live", and apps/live/config/live_example.yaml). Relative paths are relative to the working
# directory: run plv_live from the install prefix (/opt/plv; the service's WorkingDirectory), or make
# them absolute.
camera:
  device: /dev/video0
  width: 752          # must match the calibration's resolution
  height: 480
  fps: 20
  format: auto        # GREY, then Y10, then YUYV
  exposure_us: 5000   # used when the device has no V4L2_CID_EXPOSURE_ABSOLUTE
  # Kalibr/EuRoC cam0 sensor.yaml: intrinsics, distortion, T_BS = T_I_C (camera to IMU).
  calibration: share/plv/config/cam0_sensor.yaml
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
  calibration: share/plv/config/imu0_sensor.yaml
record:
  # path: /var/lib/plv/recording   # or --record DIR: an ASL folder that plv_replay replays to the same trajectory
run:
  duration_s: 3600      # then plv_live exits (at most 86400: per-frame records are preallocated for it)
  variant: plv-iekf     # plv-iekf | pl-iekf | iekf | plv-msckf | pl-msckf | msckf
  rate_hz: 200          # estimator loop
  out: plv_live_out     # poses.tum, trajectory.tum, latency.csv, summary.json (the service: --out)
