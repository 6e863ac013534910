depth:
  frame_id: camera_depth_optical_frame
  width: 640
  height: 480
  fx: 570.3
  fy: 570.3
  cx: 319.5
  cy: 239.5
  depth_scale: 0.001
  min_range: 0.5
  max_range: 4.0
fisheye:
  frame_id: fisheye_optical_frame
  width: 1280
  height: 960
  fov_deg: 182.0
  model: equidistant
  fx: 330.0
  fy: 330.0
  cx: 639.5
  cy: 479.5
  k:
  - 0.0
  - 0.0
  - 0.0
  - 0.0
extrinsics:
  R:
  - - 1.0
    - 0.0
    - 0.0
  - - 0.0
    - 1.0
    - 0.0
  - - 0.0
    - 0.0
    - 1.0
  t:
  - 0.0
  - -0.06
  - 0.0
mount:
  height_m: 1.3
  pitch_deg: 45.0
  roll_deg: 0.0
