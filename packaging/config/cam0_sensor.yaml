%YAML:1.0
# General sensor definitions.
sensor_type: camera
comment: example cam0 (the EuRoC VI-Sensor cam0 model, MT9M034, as plv_render writes it)
# The bundle's example (docs/deploy.md): replace it with your camera's Kalibr calibration. Resolution must
# be what the V4L2 device delivers (plv_live.yaml camera.width/height); T_BS is T_I_C (camera to IMU).

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0.01486554298179714, -0.9998809296982869, 0.0041402967942219095, -0.0216401454975,
         0.9995572490081728, 0.014967213324709546, 0.025715529947983005, -0.064676986768,
         -0.025774436697420133, 0.0037561883579683873, 0.9996607271779513, 0.00981073058949,
         0, 0, 0, 1]

# Camera specific definitions.
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]

