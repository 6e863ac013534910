# overlay: the picture for a person on /guidance/overlay
overlay:
  ros__parameters:
    rig_file: ''
    pair_tolerance_s: 0.04
    doors_wait_s: 0.3
    cache_frames: 20
    # picture size / fisheye size; 0.5 (the node's default) draws and publishes a quarter of the
    # pixels (JPEG decoded reduced). Full size here while test_free_space_nodes.py expects a
    # 1280x960 overlay; set 0.5 once it accepts a scaled one.
    output_scale: 1.0
