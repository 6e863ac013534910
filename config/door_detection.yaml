# door_detection: fisheye + expanded floor mask + floor plane -> /doors/poses, /doors/markers.
# Restrictive on purpose: a false door sends a blind user into a wall.
door_detection:
  ros__parameters:
    rig_file: ''               # empty: config/rig.yaml (replay passes the bag's rig.yaml)
    pair_tolerance_s: 0.04     # image / plane within this of the mask's stamp
    input_wait_s: 0.5          # a mask waits at most this for its image and plane
    image_reduction: 2         # JPEG fisheye decoded at 1/2 size (1: full, 4: quarter)
    max_rate_hz: 7.5           # doors looked for in at most 7.5 captures per second of stamp time (0: all)
    width_min_m: 0.6           # jambs' feet apart (the paper's 0.6-1.4 m)
    width_max_m: 1.4
    max_distance_m: 6.0        # jambs further than this are not paired
    door_height_min_m: 1.9     # top edge (doors are 2.0-2.1 m)
    door_height_max_m: 2.25
    min_wall_contrast: 8.0     # CIE76 door <-> wall, above and at least one side
    line_min_score: 0.7        # share of a jamb's span (0.15-1.85 m) with a vertical edge
    gradient_min: 40.0         # Sobel-x magnitude counted as an edge
    door_thickness_m: 0.12     # reported thickness; the centre sits mid-wall
