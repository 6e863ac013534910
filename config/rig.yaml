# Default rig: Asus Xtion Pro Live depth (640x480, 58.6 x 45.6 deg) and a 182 deg fisheye
# (uEye UI-3580CP + Lensagon CF5M1414, binned to 1280x960), on a chest mount at about
# 1.3 m, pitched about 45 deg down. Both cameras are fixed to one bracket, looking the same
# way; the fisheye sits 6 cm below the depth camera (its origin is -t = +0.06 m along y, down).
depth:
  frame_id: camera_depth_optical_frame
  width: 640
  height: 480
  fx: 570.3          # pixels
  fy: 570.3
  cx: 319.5
  cy: 239.5
  depth_scale: 0.001 # metres per unit of a 16UC1 image
  min_range: 0.5     # metres; returns outside [min_range, max_range] are invalid
  max_range: 4.0
fisheye:
  frame_id: fisheye_optical_frame
  width: 1280
  height: 960
  fov_deg: 182       # rays further than fov_deg/2 from the optical axis are outside the image
  model: equidistant
  fx: 330.0
  fy: 330.0
  cx: 639.5
  cy: 479.5
  k: [0.0, 0.0, 0.0, 0.0]
extrinsics:          # depth -> fisheye: p_fisheye = R * p_depth + t, metres
  R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
  t: [0.0, -0.06, 0.0]
mount:               # how the rig is worn: the floor stage's prior (optional in a rig file)
  height_m: 1.3      # depth camera's optical centre above the floor
  pitch_deg: 45.0    # depth optical axis below the horizontal (positive = looking down)
  roll_deg: 0.0      # about the depth optical axis
