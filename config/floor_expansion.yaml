# floor_expansion: fisheye image + /floor/plane + /floor/depth_mask -> /floor/expanded_mask
floor_expansion:
  ros__parameters:
    rig_file: ''                      # empty: config/rig.yaml (replay passes the bag's rig.yaml)
    pair_tolerance_s: 0.04
    input_wait_s: 0.5
    work_scale: 2
    superpixels: 800
    seeds_iterations: 1
    similarity_min: 0.7
    adaptive_slack: 0.05
    neighbour_similarity_min: 0.8
    value_ratio: 1.25
    achromatic_value_bins: 8
    achromatic_tint_bins: 4
    achromatic_tint_saturation_min: 24
    bin_smoothing: 0.15
    neighbour_value_ratio: 1.08
    watershed: true
    watershed_contrast: 0.15
    horizon_margin_deg: 1.0
    obstacle_dilate_px: 2
    body_radius_m: 0.12
    body_offset_m: 0.18
    max_area_distance_m: 20.0
    obstacle_min_height_m: 0.07
    watershed_near_m: 0.85
    watershed_far_contrast: 0.06
    watershed_far_max_m: 8.0
    border_band_px: 2
    border_completion: true
    border_min_m: 2.0
    border_cone_deg: 20.0
    border_rings: 3
    shadow_near_m: 1.5
    shadow_chroma_max: 0.03
    shadow_open_share: 0.15
    far_pockets: true
    far_open_share: 0.4
