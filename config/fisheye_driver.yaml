# fisheye_driver: 182 deg fisheye camera -> /fisheye/image_raw (bgr8) or /compressed + /fisheye/camera_info.
# The frame size comes from the rig file (fisheye.width x fisheye.height); rig_file is set by the launcher.
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/drivers/driver_options.py (FisheyeDriverOptions) and of the node module's
# wiring parameters; `ros2 param describe /fisheye_driver NAME` shows them.
fisheye_driver:
  ros__parameters: {}
