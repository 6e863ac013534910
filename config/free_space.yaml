# free_space: expanded floor -> /free_space/grid (latched) and /free_space/scan
free_space:
  ros__parameters:
    rig_file: ''                 # empty: config/rig.yaml (replay passes the bag's rig.yaml)
    pair_tolerance_s: 0.04
    input_wait_s: 1.0            # a mask with floor waits this long for a late plane (DDS repairs)
    grid.resolution_m: 0.05
    grid.x_behind_m: 2.0
    grid.x_ahead_m: 20.5
    grid.y_side_m: 20.5
    floor_threshold: 128
    obstacle_min_height_m: 0.05
    obstacle_max_height_m: 2.2
    obstacle_inflate_cells: 0    # a safety margin around depth obstacles (0: the obstacle's own cells)
    obstacle_gap_cells: 1        # join sparse far points into a solid outline without moving it
    scan_start_m: 0.3
    wearer_x_m: [-0.5, 0.15]     # the wearer's legs as a box in user_footprint: x range,
    wearer_half_width_m: 0.22    # half width and height; the floor they hide from the fisheye
    wearer_top_m: 0.9            # counts as free (0 turns this off)
