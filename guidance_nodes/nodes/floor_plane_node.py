# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
floor_plane.

/depth/image_raw -> /floor/plane, /floor/depth_mask, /floor/points, /obstacles/points, /tf,
/floor/drops (internal: where the floor drops away, floor_drops).

It also holds the rig's tf tree: the extrinsics on /tf_static (latched, once at start) and, per
capture with a floor, the /floor/plane transform on /tf too (guidance_nodes.tf_frames).

Every depth frame yields one mask and two clouds stamped by it (all zero / empty when there is no
floor or the frame is bad); the plane is published, before them, only when the mask has inliers.
Why there is no floor shows on /diagnostics. A frame whose stamp is zero, negative, duplicated, out
of order or far ahead is refused (nothing published for it), and depth/camera_info is compared with
the rig; both are said on /diagnostics. Frames are taken from DDS at once and processed by one
worker thread that keeps at most max_queued_frames waiting (the oldest dropped, dropped_overload):
in a flood the reader's queue never fills with frames processed seconds late. Parameters: rig_file
and FloorOptions (mount.*, plane.*, tracker.*, drops.*; a change rebuilds the estimator).
"""
from __future__ import annotations

import sys
import time

from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drop_message import drops_to_scan
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.flood_throttle import FloodThrottle
from guidance_nodes.floor_drops import DropEdge
from guidance_nodes.floor_drops import find_drops
from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.floor_plane_options import FloorOptions
from guidance_nodes.floor_plane_options import PlaneOptions
from guidance_nodes.floor_plane_options import RIG_RANGES
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.plane_message import floor_plane_to_transform
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.input_guard import InputGuard
from guidance_nodes.ros_support.parameters import CAPTURE_MAX_RATE
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.parameters import RIG_FILE
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from guidance_nodes.ros_support.qos import LATCHED_QOS
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.qos import TF_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.ros_support.sensor_inputs import SensorInputs
from guidance_nodes.tf_frames import rig_static_transform
from guidance_nodes.tf_frames import tf_message
from guidance_nodes.work_queue import DropOldestWorker
from msg_adapters import array_to_image
from msg_adapters import depth_to_metres
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import points_to_cloud
from msg_adapters import stamp_to_ns
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from sensor_msgs.msg import PointCloud2
from tf2_msgs.msg import TFMessage

PARAMS = (   # node wiring; the rest are options (declare_options)
    RIG_FILE, CAPTURE_MAX_RATE,
    ParamSpec('max_queued_frames', 2,
              'depth frames waiting for the worker at most; beyond, the oldest is dropped',
              read_only=True, low=1, high=100),
)


class FloorPlaneNode(Node):
    NODE_NAME = 'floor_plane'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        self.throttle = FloodThrottle(p.max_rate_hz)
        self._worker: DropOldestWorker[int] = DropOldestWorker(p.max_queued_frames,
                                                               name='floor_plane')
        self.model = depth_model(self.rig.depth)
        in_range = PlaneOptions(min_range_m=self.rig.depth.min_range,
                                max_range_m=self.rig.depth.max_range)
        self._use_now(declare_options(self, FloorOptions(plane=in_range), on_change=self._use,
                                      exclude=RIG_RANGES))
        self.health = NodeHealth(self, 'floor plane')
        self.guard = InputGuard(self, self.health)
        self.guard.watch_camera_info(topics.DEPTH_INFO, self.rig.depth)
        rel = topics.relative
        self.plane_pub = self.create_publisher(TransformStamped, rel(topics.FLOOR_PLANE),
                                               STREAM_QOS)
        self.mask_pub = self.create_publisher(Image, rel(topics.FLOOR_DEPTH_MASK), STREAM_QOS)
        self.floor_pub = self.create_publisher(PointCloud2, rel(topics.FLOOR_POINTS), STREAM_QOS)
        self.obstacle_pub = self.create_publisher(PointCloud2, rel(topics.OBSTACLE_POINTS),
                                                  STREAM_QOS)
        self.drops_pub = self.create_publisher(LaserScan, rel(topics.FLOOR_DROPS), STREAM_QOS)
        self.tf_pub = self.create_publisher(TFMessage, topics.TF, TF_QOS)
        self.tf_static_pub = self.create_publisher(TFMessage, topics.TF_STATIC, LATCHED_QOS)
        self.tf_static_pub.publish(
            tf_message([rig_static_transform(self.rig, self.get_clock().now().nanoseconds)])
        )
        # reliable and best-effort depth publishers alike
        self.inputs = SensorInputs(self, self.health)
        self.inputs.subscribe(Image, rel(topics.DEPTH_IMAGE), self._on_depth,
                              depth=CAPTURE_QOS.depth)

    def _use(self, options: FloorOptions) -> None:
        """Apply a runtime change: the new estimator goes in on the worker, between two frames."""
        self._worker.submit(-1, self._use_now, options, droppable=False)

    def _use_now(self, options: FloorOptions) -> None:
        self.estimator = FloorEstimator.from_options(self.model, options, mount=self.rig.mount)
        self.drop_options = options.drops

    def _drops(self, depth_m: np.ndarray, plane) -> DropEdge | None:
        """Where the floor drops away under this frame's plane (None without a plane)."""
        if plane is None:
            return None
        edge = find_drops(depth_m, self.model, plane, options=self.drop_options,
                          min_range_m=self.rig.depth.min_range,
                          max_range_m=self.rig.depth.max_range)
        self.health.set_value('drop_ahead_m', f'{float(edge.ranges_m[edge.seen].min()):.2f}'
                              if edge.seen.any()
                              else 'none')
        return edge

    def _on_depth(self, msg: Image) -> None:
        arrived = time.monotonic()
        self.health.frame_in()
        # said on /diagnostics; nothing published
        if not self.guard.stamp_ok(topics.DEPTH_IMAGE, msg):
            return
        stamp = stamp_to_ns(msg.header.stamp)
        if not self.throttle.admit(stamp):   # a flood: thinned to max_rate_hz by stamps, counted
            self.health.set_value('skipped_over_rate', self.throttle.skipped)
            return
        _job, dropped = self._worker.submit(stamp, self._process, msg, stamp, arrived)
        if dropped:
            self.health.set_value('dropped_overload', self._worker.dropped)

    def _process(self, msg: Image, stamp: int, arrived: float) -> None:
        """On the worker thread: one depth frame's outputs."""
        try:
            self._process_frame(msg, stamp, arrived)
        except (
            Exception
        ) as err:  # noqa: BLE001 - it would vanish in the job's Future: say it, go on
            self.get_logger().error(f'depth frame {stamp} failed: {type(err).__name__}: {err}',
                                    throttle_duration_sec=5.0)
            self.health.reject(Failure(Reason.INTERNAL,
                                       f'depth frame failed: {type(err).__name__}: {err}'))

    def _process_frame(self, msg: Image, stamp: int, arrived: float) -> None:
        shape = (self.rig.depth.height, self.rig.depth.width)
        try:
            depth_m = depth_to_metres(msg, self.rig.depth.depth_scale)
            if depth_m.shape != shape:
                raise MessageError(
                    f'depth image is {msg.width}x{msg.height}, the rig says {shape[1]}x{shape[0]}'
                )
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_DEPTH, str(err)), topic=topics.DEPTH_IMAGE)
            empty = np.zeros((0, 3), np.float32)
            self._publish(stamp, None, np.zeros(shape, bool), empty, empty, None, arrived)
            return
        result = self.estimator.process(depth_m, stamp)
        if result.plane is None:
            self.health.set_status('warn', f'no floor: {result.reason}')
        else:
            self.health.set_status('ok', 'floor found' if not result.reason else result.reason)
            self.health.set_value('plane_height_m', f'{result.plane.height_m:.3f}')
        self.health.set_value('plane_status', result.status)
        drops = self._drops(depth_m, result.plane if result.floor_mask.any() else None)
        self._publish(stamp, result.plane, result.floor_mask, result.floor_points,
                      result.obstacle_points,
                      drops, arrived)

    def _publish(self, stamp: int, plane, mask: np.ndarray, floor_points: np.ndarray,
                 obstacle_points: np.ndarray, drops: DropEdge | None, arrived: float) -> None:
        header = make_header(stamp, self.rig.depth.frame_id)
        if plane is not None and mask.any():
            floor = floor_plane_to_transform(plane, header, topics.FOOTPRINT_FRAME)
            self.plane_pub.publish(floor)
            self.tf_pub.publish(tf_message([floor]))
        self.mask_pub.publish(array_to_image(mask.view(np.uint8) * np.uint8(255), 'mono8', header))
        # no reader in the graph: build it only for one
        if self.floor_pub.get_subscription_count():
            self.floor_pub.publish(points_to_cloud(floor_points, header))
        self.obstacle_pub.publish(points_to_cloud(obstacle_points, header))
        self.drops_pub.publish(drops_to_scan(drops, stamp))
        self.health.frame_out(time.monotonic() - arrived)

    def destroy_node(self) -> None:
        self._worker.shutdown(wait=True)
        super().destroy_node()


def main(args=None) -> int:
    return run_node(FloorPlaneNode, args)


if __name__ == '__main__':
    sys.exit(main())
