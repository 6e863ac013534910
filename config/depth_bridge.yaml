# depth_bridge: OpenNI2 depth (Asus Xtion Pro Live) -> /depth/image_raw (16UC1) + /depth/camera_info.
# The frame size comes from the rig file (depth.width x depth.height); rig_file is set by the launcher.
depth_bridge:
  ros__parameters:
    rig_file: ''               # '' = config/rig.yaml (the launcher passes the rig)
    uri: ''                    # '' = first OpenNI2 device; a device URI (1d27/0601@1/5); or FILE.oni
    replay_bag: ''             # a rosbag2 folder replayed in place of the device (no camera needed)
    library_dir: ''            # folder of libOpenNI2.so; '' = OPENNI2_REDIST64 or the system folders
    fps: 30
    read_timeout_s: 2.0        # no frame for this long = camera lost (then retried)
    reconnect_initial_s: 0.5   # retry delays double from this ...
    reconnect_max_s: 5.0       # ... up to this
