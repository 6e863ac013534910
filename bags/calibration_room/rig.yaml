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
  - - 0.9975646067787172
    - -0.04329599245164563
    - -0.05468374840892395
  - - 0.0403735205861062
    - 0.9977533497533666
    - -0.053462434394810666
  - - 0.05687560230807851
    - 0.051124456902379135
    - 0.9970714396514073
  t:
  - 0.03
  - -0.036
  - -0.032
mount:
  height_m: 1.3
  pitch_deg: 45.0
  roll_deg: 0.0
