# overlay: the picture for a person on /guidance/overlay
overlay:
  ros__parameters:
    rig_file: ''
    pair_tolerance_s: 0.04
    doors_wait_s: 0.3
    cache_frames: 20
    output_scale: 0.5          # picture size / fisheye size (JPEG decoded reduced to it; 1.0: full size)
    max_rate_hz: 7.5           # pictures per second of stamp time: every other capture at 15 Hz (0: all)
