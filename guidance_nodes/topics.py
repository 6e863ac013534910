# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Topic names and frame ids fixed by the interface contract.

The names here are absolute, as bags, the recorder, the player and the contract checker see them
in the root namespace. Nodes take them through relative(): a relative name resolves to the same
name in the root namespace, and a node started with `-r __ns:=/rig` or a remapping rule moves it.
/tf, /tf_static and /diagnostics stay absolute in the nodes too, as tf2_ros and
diagnostic_updater have them: one tf tree and one diagnostics stream per robot, which
`-r /tf:=tf` puts under a namespace when a user wants that.
"""

# The rig file's default frame ids (nodes stamp with the rig's rig.depth.frame_id,
# rig.fisheye.frame_id).
DEPTH_FRAME = 'camera_depth_optical_frame'
FISHEYE_FRAME = 'fisheye_optical_frame'
FOOTPRINT_FRAME = 'user_footprint'

DEPTH_IMAGE = '/depth/image_raw'
DEPTH_INFO = '/depth/camera_info'
FISHEYE_IMAGE = '/fisheye/image_raw'
FISHEYE_COMPRESSED = '/fisheye/image_raw/compressed'
FISHEYE_INFO = '/fisheye/camera_info'

FLOOR_PLANE = '/floor/plane'
FLOOR_DEPTH_MASK = '/floor/depth_mask'
FLOOR_POINTS = '/floor/points'
OBSTACLE_POINTS = '/obstacles/points'
FLOOR_EXPANDED_MASK = '/floor/expanded_mask'
# Internal (not in the contract): where the floor drops away, floor_plane -> floor_expansion,
# free_space.
FLOOR_DROPS = '/floor/drops'
FREE_SPACE_SCAN = '/free_space/scan'
FREE_SPACE_GRID = '/free_space/grid'
DOOR_POSES = '/doors/poses'
DOOR_MARKERS = '/doors/markers'
GUIDANCE_SECTORS = '/guidance/sectors'
GUIDANCE_COMMAND = '/guidance/command'
GUIDANCE_OVERLAY = '/guidance/overlay'
DIAGNOSTICS = '/diagnostics'
TF = '/tf'
TF_STATIC = '/tf_static'

TRUTH_FLOOR_MASK = '/ground_truth/fisheye_floor_mask'
TRUTH_DOORS = '/ground_truth/doors'
TRUTH_SECTORS = '/ground_truth/sectors'

INPUT_TOPICS = (DEPTH_IMAGE, DEPTH_INFO, FISHEYE_IMAGE, FISHEYE_COMPRESSED, FISHEYE_INFO)
OUTPUT_TOPICS = (FLOOR_PLANE, FLOOR_DEPTH_MASK, FLOOR_POINTS, OBSTACLE_POINTS, FLOOR_EXPANDED_MASK,
                 FREE_SPACE_SCAN, FREE_SPACE_GRID, DOOR_POSES, DOOR_MARKERS, GUIDANCE_SECTORS,
                 GUIDANCE_COMMAND, GUIDANCE_OVERLAY)
TF_TOPICS = (TF_STATIC, TF)   # the tf tree (floor_plane publishes both)
TRUTH_TOPICS = (TRUTH_FLOOR_MASK, TRUTH_DOORS, TRUTH_SECTORS)


def relative(topic: str) -> str:
    """
    Return the name a node uses for a contract topic.

    Relative, so its namespace and remappings apply.
    """
    return topic.lstrip('/')
