# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Conversions between numpy arrays and ROS 2 messages.

For rclpy and rosbags message objects alike. Reading is duck-typed (rclpy's array.array fields
and rosbags' numpy fields both work, without copies where the layout allows; results that view a
message are read-only). Writing takes ``types=RCLPY`` (default, rclpy classes) or
``types=ROSBAGS`` (rosbags dataclasses of the Jazzy type store, ready for
``ROSBAGS.typestore.serialize_cdr``). Malformed messages raise MessageError.
"""
from msg_adapters.camera_info import camera_info_from_rig
from msg_adapters.compressed import bgr_to_compressed
from msg_adapters.compressed import colour_image_to_bgr
from msg_adapters.compressed import compressed_format
from msg_adapters.compressed import compressed_to_bgr
from msg_adapters.compressed import declared_size
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
from msg_adapters.factories import ROSBAGS
from msg_adapters.image import array_to_image
from msg_adapters.image import depth_to_metres
from msg_adapters.image import ENCODINGS
from msg_adapters.image import image_to_array
from msg_adapters.image import image_to_bgr
from msg_adapters.laser_scan import ranges_to_scan
from msg_adapters.laser_scan import scan_angles
from msg_adapters.laser_scan import scan_to_ranges
from msg_adapters.markers import Cube
from msg_adapters.markers import marker_array_cubes
from msg_adapters.markers import marker_array_stamp
from msg_adapters.occupancy_grid import grid_to_occupancy
from msg_adapters.occupancy_grid import occupancy_to_grid
from msg_adapters.point_cloud import cloud_field
from msg_adapters.point_cloud import cloud_records
from msg_adapters.point_cloud import cloud_to_points
from msg_adapters.point_cloud import points_to_cloud
from msg_adapters.poses import pose_array_to_matrices
from msg_adapters.poses import poses_to_pose_array
from msg_adapters.stamps import header_to_ns
from msg_adapters.stamps import make_header
from msg_adapters.stamps import ns_to_stamp
from msg_adapters.stamps import stamp_to_ns
from msg_adapters.transform import check_matrix
from msg_adapters.transform import matrix_to_pose
from msg_adapters.transform import matrix_to_transform
from msg_adapters.transform import pose_to_matrix
from msg_adapters.transform import quaternion_to_rotation
from msg_adapters.transform import rotation_to_quaternion
from msg_adapters.transform import transform_to_matrix

__all__ = [
    'MessageError', 'MessageTypes', 'RCLPY', 'ROSBAGS',
    'stamp_to_ns', 'ns_to_stamp', 'make_header', 'header_to_ns',
    'ENCODINGS', 'image_to_array', 'array_to_image', 'depth_to_metres', 'image_to_bgr',
    'colour_image_to_bgr', 'compressed_to_bgr', 'bgr_to_compressed', 'compressed_format',
    'declared_size', 'points_to_cloud', 'cloud_to_points', 'cloud_field', 'cloud_records',
    'camera_info_from_rig',
    'matrix_to_transform', 'transform_to_matrix', 'matrix_to_pose', 'pose_to_matrix',
    'rotation_to_quaternion', 'quaternion_to_rotation', 'check_matrix',
    'grid_to_occupancy', 'occupancy_to_grid', 'ranges_to_scan', 'scan_to_ranges', 'scan_angles',
    'poses_to_pose_array', 'pose_array_to_matrices', 'Cube', 'marker_array_cubes',
    'marker_array_stamp']
