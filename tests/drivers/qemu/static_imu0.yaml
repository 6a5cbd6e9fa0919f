%YAML:1.0
# The QEMU guest's IMU (e2e_live.sh): the stream e2e_live.sh generates for plv_can_imu_sender, a sensor
# at rest with white noise of these densities (sigma = density * sqrt(rate_hz) per sample) and no bias.
# The values are EuRoC's ADIS16448 (V1_01_easy imu0/sensor.yaml). T_BS: the body frame is the IMU frame.
sensor_type: imu
comment: generated IMU at rest (QEMU guest)
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.0,
         0.0, 1.0, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 200
gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]
gyroscope_random_walk: 1.9393e-05       # [ rad / s^2 / sqrt(Hz) ]
accelerometer_noise_density: 2.0000e-3  # [ m / s^2 / sqrt(Hz) ]
accelerometer_random_walk: 3.0000e-3    # [ m / s^3 / sqrt(Hz) ]
