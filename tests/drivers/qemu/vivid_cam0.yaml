%YAML:1.0
# The QEMU guest's camera (e2e_live.sh): vivid at 320x180 GREY, 10 fps. vivid renders a test pattern, not an
# optical image: no lens, so an ideal pinhole (no distortion) whose focal length gives a ~70 degree
# horizontal field of view. T_BS (camera to IMU) is EuRoC's cam0 extrinsic: the camera looks along the
# IMU's z axis, horizontally when the IMU's x axis points up (the generated IMU stream at rest).
sensor_type: camera
comment: vivid test pattern (QEMU guest)
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 10
resolution: [320, 180]
camera_model: pinhole
intrinsics: [230.0, 230.0, 160.0, 90.0] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [0.0, 0.0, 0.0, 0.0]
