# fisheye_driver: 182 deg fisheye camera -> /fisheye/image_raw (bgr8) or /compressed + /fisheye/camera_info.
# The frame size comes from the rig file (fisheye.width x fisheye.height); rig_file is set by the launcher.
fisheye_driver:
  ros__parameters:
    rig_file: ''               # '' = config/rig.yaml (the launcher passes the rig)
    source: v4l2               # v4l2 (OpenCV CAP_V4L2) or ueye (pyueye + IDS Software Suite)
    replay_bag: ''             # a rosbag2 folder replayed in place of the camera (no camera needed)
    device: /dev/video0        # V4L2: a /dev/v4l/by-id/... link keeps its name across USB ports
    camera_id: 0               # uEye: 0 = first camera found
    fps: 15.0
    exposure_us: 0.0           # 0 = automatic exposure
    fourcc: MJPG               # V4L2 pixel format asked for first
    binning: 2                 # uEye UI-3580CP: 2560x1920 sensor, 2x binning = 1280x960
    compressed: false          # true: publish /fisheye/image_raw/compressed (jpeg) instead
    jpeg_quality: 90
    read_timeout_s: 2.0
    reconnect_initial_s: 0.5
    reconnect_max_s: 5.0
