"""guidance-calibrate: the rig's extrinsics from line correspondences (the paper's eqs. (1), (2)) and its mount."""
