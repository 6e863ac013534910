# overlay: the picture for a person on /guidance/overlay
overlay:
  ros__parameters:
    rig_file: ''
    pair_tolerance_s: 0.04
    doors_wait_s: 0.3
    cache_frames: 20
