# floor_plane: /depth/image_raw -> /floor/plane, /floor/depth_mask, /floor/points, /obstacles/points
floor_plane:
  ros__parameters:
    rig_file: ''                      # empty: config/rig.yaml (replay passes the bag's rig.yaml)
    mount.pitch_deg: 45.0             # the chest mount looks about 45 deg down
    mount.roll_deg: 0.0
    mount.tolerance_deg: 25.0         # a wall ahead is 45 deg from the expected up: never the floor
    mount.min_height_m: 0.8
    mount.max_height_m: 2.0
    ransac.stride_px: 4
    ransac.hypotheses: 300
    ransac.search_every_n_frames: 3   # full search every 3rd frame; between, the tracked plane is re-fitted
    ransac.inlier_threshold_m: 0.03
    ransac.min_inlier_points: 150
    ransac.min_floor_area_m2: 0.15
    mask_threshold_m: 0.03
    mask_threshold_per_m2: 0.0025
    obstacle_min_height_m: 0.05
    obstacle_max_height_m: 2.0
    cloud_stride_px: 2                # obstacle points: every 2nd pixel (free_space, floor_expansion)
    floor_cloud_stride_px: 4          # floor points: every 4th pixel (for planners and recordings)
    tracker.max_jump_deg: 10.0
    tracker.max_jump_m: 0.15
    tracker.hold_s: 0.5               # the last good plane stands in for at most this long
    tracker.smoothing_time_s: 0.03   # frames 33 ms apart blend 2:1; 0.3 s apart, the new one wins
    tracker.confirm_frames: 3
