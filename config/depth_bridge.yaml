# depth_bridge: OpenNI2 depth (Asus Xtion Pro Live) -> /depth/image_raw (16UC1) + /depth/camera_info.
# The frame size comes from the rig file (depth.width x depth.height); rig_file is set by the launcher.
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/drivers/driver_options.py (DepthDriverOptions) and of the node module's
# wiring parameters; `ros2 param describe /depth_bridge NAME` shows them.
depth_bridge:
  ros__parameters: {}
