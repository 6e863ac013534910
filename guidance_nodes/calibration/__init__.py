# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-calibrate.

The rig's extrinsics from line correspondences (the paper's eqs. (1), (2)) and its mount.
"""
