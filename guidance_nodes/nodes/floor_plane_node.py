"""floor_plane: /depth/image_raw -> /floor/plane, /floor/depth_mask, /floor/points, /obstacles/points, /tf.

It also holds the rig's tf tree: the extrinsics on /tf_static (latched, once at start) and, per
capture with a floor, the /floor/plane transform on /tf too (guidance_nodes.tf_frames).

Every depth frame yields one mask and two clouds stamped by it (all zero / empty when there is
no floor or the frame is bad); the plane is published, before them, only when the mask has
inliers. Why there is no floor shows on /diagnostics.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from sensor_msgs.msg import Image, PointCloud2
from tf2_msgs.msg import TFMessage

from guidance_nodes import paths, topics
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.floor_plane import FloorEstimator, FloorTracker, MountPrior, PlaneOptions
from guidance_nodes.plane_message import floor_plane_to_transform
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import ParamSpec, declare_parameters
from guidance_nodes.ros_support.qos import CAPTURE_QOS, LATCHED_QOS, STREAM_QOS, TF_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.tf_frames import rig_static_transform, tf_message
from msg_adapters import (MessageError, array_to_image, depth_to_metres, make_header,
                          points_to_cloud, stamp_to_ns)

PARAMS = (
    ParamSpec('rig_file', '', 'rig.yaml with the depth intrinsics (empty: config/rig.yaml)'),
    ParamSpec('mount.pitch_deg', 45.0, 'expected pitch of the depth camera below the horizontal'),
    ParamSpec('mount.roll_deg', 0.0, 'expected roll of the depth camera about its optical axis'),
    ParamSpec('mount.tolerance_deg', 25.0, 'largest angle between the floor normal and the expected up'),
    ParamSpec('mount.min_height_m', 0.8, 'lowest plausible camera height above the floor'),
    ParamSpec('mount.max_height_m', 2.0, 'highest plausible camera height above the floor'),
    ParamSpec('ransac.stride_px', 4, 'depth pixels sampled for the plane search, every n-th'),
    ParamSpec('ransac.hypotheses', 300, 'RANSAC plane hypotheses per frame'),
    ParamSpec('ransac.search_every_n_frames', 3, 'full search every n-th frame; between, re-fit the tracked plane'),
    ParamSpec('ransac.inlier_threshold_m', 0.03, 'distance of a search inlier to its plane'),
    ParamSpec('ransac.min_inlier_points', 150, 'sampled inliers a floor needs'),
    ParamSpec('ransac.min_floor_area_m2', 0.15, 'floor area a floor needs'),
    ParamSpec('mask_threshold_m', 0.03, 'floor mask: |height| <= mask_threshold_m + per_m2 * z^2'),
    ParamSpec('mask_threshold_per_m2', 0.0025, 'growth of the floor band with range (depth noise)'),
    ParamSpec('obstacle_min_height_m', 0.05, 'obstacle points start this high above the floor'),
    ParamSpec('obstacle_max_height_m', 2.0, 'and end this high (what blocks a walking person)'),
    ParamSpec('cloud_stride_px', 2, 'published obstacle points: every n-th pixel'),
    ParamSpec('floor_cloud_stride_px', 4, 'published floor points: every n-th pixel'),
    ParamSpec('tracker.max_jump_deg', 10.0, 'a plane tilting more than this between frames is a jump'),
    ParamSpec('tracker.max_jump_m', 0.15, 'a plane moving more than this between frames is a jump'),
    ParamSpec('tracker.hold_s', 0.5, 'how long the last good plane may stand in for a missing one'),
    ParamSpec('tracker.smoothing_time_s', 0.03, 'time constant of the plane blending (0: no smoothing)'),
    ParamSpec('tracker.confirm_frames', 3, 'consecutive agreeing frames that confirm a jump'),
)


class FloorPlaneNode(Node):
    NODE_NAME = 'floor_plane'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        p = declare_parameters(self, PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        d = self.rig.depth
        prior = MountPrior(p.mount_pitch_deg, p.mount_roll_deg, p.mount_tolerance_deg,
                           p.mount_min_height_m, p.mount_max_height_m)
        options = PlaneOptions(
            stride_px=p.ransac_stride_px, hypotheses=p.ransac_hypotheses,
            search_every_n_frames=p.ransac_search_every_n_frames,
            inlier_threshold_m=p.ransac_inlier_threshold_m, min_inlier_points=p.ransac_min_inlier_points,
            min_floor_area_m2=p.ransac_min_floor_area_m2, mask_threshold_m=p.mask_threshold_m,
            mask_threshold_per_m2=p.mask_threshold_per_m2, obstacle_min_height_m=p.obstacle_min_height_m,
            obstacle_max_height_m=p.obstacle_max_height_m, cloud_stride_px=p.cloud_stride_px,
            floor_cloud_stride_px=p.floor_cloud_stride_px,
            min_range_m=d.min_range, max_range_m=d.max_range)
        tracker = FloorTracker(max_jump_deg=p.tracker_max_jump_deg, max_jump_m=p.tracker_max_jump_m,
                               hold_s=p.tracker_hold_s, smoothing_time_s=p.tracker_smoothing_time_s,
                               confirm_frames=p.tracker_confirm_frames)
        self.estimator = FloorEstimator(depth_model(d), prior=prior, options=options, tracker=tracker)
        self.health = NodeHealth(self, 'floor plane')
        self.plane_pub = self.create_publisher(TransformStamped, topics.FLOOR_PLANE, STREAM_QOS)
        self.mask_pub = self.create_publisher(Image, topics.FLOOR_DEPTH_MASK, STREAM_QOS)
        self.floor_pub = self.create_publisher(PointCloud2, topics.FLOOR_POINTS, STREAM_QOS)
        self.obstacle_pub = self.create_publisher(PointCloud2, topics.OBSTACLE_POINTS, STREAM_QOS)
        self.tf_pub = self.create_publisher(TFMessage, topics.TF, TF_QOS)
        self.tf_static_pub = self.create_publisher(TFMessage, topics.TF_STATIC, LATCHED_QOS)
        self.tf_static_pub.publish(tf_message([rig_static_transform(self.rig, self.get_clock().now().nanoseconds)]))
        self.create_subscription(Image, topics.DEPTH_IMAGE, self._on_depth, CAPTURE_QOS)

    def _on_depth(self, msg: Image) -> None:
        arrived = time.monotonic()
        self.health.frame_in()
        stamp = stamp_to_ns(msg.header.stamp)
        shape = (self.rig.depth.height, self.rig.depth.width)
        try:
            depth_m = depth_to_metres(msg, self.rig.depth.depth_scale)
            if depth_m.shape != shape:
                raise MessageError(f'depth image is {msg.width}x{msg.height}, the rig says {shape[1]}x{shape[0]}')
        except MessageError as err:
            self.health.reject(f'bad /depth/image_raw: {err}')
            empty = np.zeros((0, 3), np.float32)
            self._publish(stamp, None, np.zeros(shape, bool), empty, empty, arrived)
            return
        result = self.estimator.process(depth_m, stamp)
        if result.plane is None:
            self.health.set_status('warn', f'no floor: {result.reason}')
        else:
            self.health.set_status('ok', 'floor found' if not result.reason else result.reason)
            self.health.set_value('plane_height_m', f'{result.plane.height_m:.3f}')
        self.health.set_value('plane_status', result.status)
        self._publish(stamp, result.plane, result.floor_mask, result.floor_points, result.obstacle_points,
                      arrived)

    def _publish(self, stamp: int, plane, mask: np.ndarray, floor_points: np.ndarray,
                 obstacle_points: np.ndarray, arrived: float) -> None:
        header = make_header(stamp, topics.DEPTH_FRAME)
        if plane is not None and mask.any():
            floor = floor_plane_to_transform(plane, header, topics.FOOTPRINT_FRAME)
            self.plane_pub.publish(floor)
            self.tf_pub.publish(tf_message([floor]))
        self.mask_pub.publish(array_to_image(mask.view(np.uint8) * np.uint8(255), 'mono8', header))
        if self.floor_pub.get_subscription_count():   # no reader in the graph: build it only for one
            self.floor_pub.publish(points_to_cloud(floor_points, header))
        self.obstacle_pub.publish(points_to_cloud(obstacle_points, header))
        self.health.frame_out(time.monotonic() - arrived)


def main(args=None) -> int:
    return run_node(FloorPlaneNode, args)


if __name__ == '__main__':
    sys.exit(main())
