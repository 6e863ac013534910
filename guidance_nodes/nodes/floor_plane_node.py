"""floor_plane: /depth/image_raw -> /floor/plane, /floor/depth_mask, /floor/points, /obstacles/points, /tf.

It also holds the rig's tf tree: the extrinsics on /tf_static (latched, once at start) and, per
capture with a floor, the /floor/plane transform on /tf too (guidance_nodes.tf_frames).

Every depth frame yields one mask and two clouds stamped by it (all zero / empty when there is
no floor or the frame is bad); the plane is published, before them, only when the mask has
inliers. Why there is no floor shows on /diagnostics. Parameters: rig_file and FloorOptions
(mount.*, plane.*, tracker.*; a change rebuilds the estimator).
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
from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.floor_plane_options import RIG_RANGES, FloorOptions, PlaneOptions
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.plane_message import floor_plane_to_transform
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import RIG_FILE, declare_options, declare_parameters
from guidance_nodes.ros_support.qos import CAPTURE_QOS, LATCHED_QOS, STREAM_QOS, TF_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.tf_frames import rig_static_transform, tf_message
from msg_adapters import MessageError, array_to_image, depth_to_metres, make_header, points_to_cloud, stamp_to_ns


PARAMS = (RIG_FILE,)   # node wiring; the rest are options (declare_options)


class FloorPlaneNode(Node):
    NODE_NAME = 'floor_plane'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.rig = load_rig(declare_parameters(self, PARAMS).rig_file or paths.default_rig_file())
        self.model = depth_model(self.rig.depth)
        in_range = PlaneOptions(min_range_m=self.rig.depth.min_range, max_range_m=self.rig.depth.max_range)
        self._use(declare_options(self, FloorOptions(plane=in_range), on_change=self._use, exclude=RIG_RANGES))
        self.health = NodeHealth(self, 'floor plane')
        self.plane_pub = self.create_publisher(TransformStamped, topics.FLOOR_PLANE, STREAM_QOS)
        self.mask_pub = self.create_publisher(Image, topics.FLOOR_DEPTH_MASK, STREAM_QOS)
        self.floor_pub = self.create_publisher(PointCloud2, topics.FLOOR_POINTS, STREAM_QOS)
        self.obstacle_pub = self.create_publisher(PointCloud2, topics.OBSTACLE_POINTS, STREAM_QOS)
        self.tf_pub = self.create_publisher(TFMessage, topics.TF, TF_QOS)
        self.tf_static_pub = self.create_publisher(TFMessage, topics.TF_STATIC, LATCHED_QOS)
        self.tf_static_pub.publish(tf_message([rig_static_transform(self.rig, self.get_clock().now().nanoseconds)]))
        self.create_subscription(Image, topics.DEPTH_IMAGE, self._on_depth, CAPTURE_QOS)

    def _use(self, options: FloorOptions) -> None:
        self.estimator = FloorEstimator.from_options(self.model, options, mount=self.rig.mount)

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
