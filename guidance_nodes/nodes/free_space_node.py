# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
free_space.

/floor/expanded_mask + /floor/plane + /obstacles/points (+ /floor/drops) -> /free_space/grid,
/free_space/scan.

Every expanded mask yields one grid (latched, as map_server) and one scan stamped by it. The
plane and the obstacle points are paired by stamp (exact, else nearest within
pair_tolerance_s); a mask with floor waits up to input_wait_s for them, then goes without. The
drop edge (internal /floor/drops, at the plane's stamp) is waited for while something publishes it.
Parameters: wiring (read-only) and GridSpec (grid.*) and FreeSpaceOptions (a change applies
from the next mask).
"""
from __future__ import annotations

import math
import sys
import time

from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.drop_message import scan_to_drops
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.free_space import compute_free_space
from guidance_nodes.free_space import FreeSpaceOptions
from guidance_nodes.free_space import GridSpec
from guidance_nodes.free_space import prepare_tables
from guidance_nodes.free_space import SCAN_ANGLE_INCREMENT_DEG
from guidance_nodes.free_space import SCAN_ANGLE_MIN_DEG
from guidance_nodes.free_space import SCAN_RANGE_MAX_M
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.plane_message import transform_to_floor_plane
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import PAIR_TOLERANCE
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.parameters import RIG_FILE
from guidance_nodes.ros_support.qos import CAPTURE_CACHE_FRAMES
from guidance_nodes.ros_support.qos import CAPTURE_QOS
from guidance_nodes.ros_support.qos import LATCHED_QOS
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.qos import WAIT_CHECK_PERIOD_S
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.stamp_pairing import Answer
from guidance_nodes.stamp_pairing import CapturePairing
from guidance_nodes.stamp_pairing import Input
from guidance_nodes.stamp_pairing import seconds_to_ns
from msg_adapters import cloud_to_points
from msg_adapters import grid_to_occupancy
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import ranges_to_scan
from msg_adapters import stamp_to_ns
from nav_msgs.msg import OccupancyGrid
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from sensor_msgs.msg import PointCloud2

PARAMS = (RIG_FILE, PAIR_TOLERANCE,
          ParamSpec('input_wait_s', 1.0,
                    'how long a mask with floor waits for its plane and obstacles (s)',
                    read_only=True, low=0.0, high=10.0))


class FreeSpaceNode(Node):
    NODE_NAME = 'free_space'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, PARAMS)
        self.rig = load_rig(p.rig_file or paths.default_rig_file())
        self.model = fisheye_model(self.rig.fisheye)
        self.health = NodeHealth(self, 'free space')
        self.spec = declare_options(self, GridSpec(), prefix='grid.', on_change=self._use_grid)
        self.options = declare_options(self, FreeSpaceOptions(), on_change=self._use_options)
        self._outside = False   # the grid is outside the contract's
        self._use_grid(self.spec)
        self.pairing: CapturePairing[np.ndarray | None] = CapturePairing(
            (Input('plane', CAPTURE_CACHE_FRAMES), Input('obstacles', CAPTURE_CACHE_FRAMES),
             Input('drops', CAPTURE_CACHE_FRAMES, via='plane')),
            tolerance_ns=seconds_to_ns(p.pair_tolerance_s), input_wait_s=p.input_wait_s,
            needs=self._needs)
        rel = topics.relative
        self.grid_pub = self.create_publisher(OccupancyGrid, rel(topics.FREE_SPACE_GRID),
                                              LATCHED_QOS)
        self.scan_pub = self.create_publisher(LaserScan, rel(topics.FREE_SPACE_SCAN), STREAM_QOS)
        self.create_subscription(Image, rel(topics.FLOOR_EXPANDED_MASK), self._on_mask,
                                 CAPTURE_QOS)
        self.create_subscription(LaserScan, rel(topics.FLOOR_DROPS), self._on_drops, CAPTURE_QOS)
        self.create_subscription(TransformStamped, rel(topics.FLOOR_PLANE), self._on_plane,
                                 CAPTURE_QOS)
        self.create_subscription(PointCloud2, rel(topics.OBSTACLE_POINTS), self._on_obstacles,
                                 CAPTURE_QOS)
        self.create_timer(WAIT_CHECK_PERIOD_S, self._flush)

    def _use_grid(self, spec: GridSpec) -> None:
        self.spec = spec
        outside = spec.resolution_m > 0.05 or spec.x_ahead_m < 15 or spec.y_side_m < 10
        if outside:
            self.health.set_status(
                'warn', 'grid smaller or coarser than the contract (0.05 m, 15 m, 10 m)'
            )
        elif self._outside:   # a runtime change made it good again
            self.health.set_status('ok', 'grid as the contract wants')
        self._outside = outside
        # now rather than on the next frame
        prepare_tables(self.model, spec, options=self.options)

    def _use_options(self, options: FreeSpaceOptions) -> None:
        self.options = options
        prepare_tables(self.model, self.spec, options=options)

    def _on_plane(self, msg: TransformStamped) -> None:
        self._store('plane', msg, topics.FLOOR_PLANE, transform_to_floor_plane, Reason.BAD_PLANE)

    def _on_obstacles(self, msg: PointCloud2) -> None:
        self._store('obstacles', msg, topics.OBSTACLE_POINTS, cloud_to_points)

    def _on_drops(self, msg: LaserScan) -> None:
        """
        floor_plane's drop edge (internal /floor/drops).

        The grid is occupied along it, unknown past it.
        """
        self._store('drops', msg, topics.FLOOR_DROPS, scan_to_drops)

    def _store(self, name: str, msg, topic: str, decode,
               reason: Reason = Reason.BAD_MESSAGE) -> None:
        try:
            self.pairing.put(name, stamp_to_ns(msg.header.stamp), decode(msg))
        except (MessageError, ValueError) as err:
            self.health.reject(Failure(reason, str(err)), topic=topic)
        self._flush()

    def _needs(self, mask: np.ndarray | None, matches) -> tuple[str, ...]:
        """
        Return _needs, and the drop edge of a mask with floor.

        The drop edge only while something publishes /floor/drops.
        """
        needed = _needs(mask, matches)
        return (
            needed + ('drops',)
            if needed and self.count_publishers(topics.relative(topics.FLOOR_DROPS)) else needed)

    def _on_mask(self, msg: Image) -> None:
        self.health.frame_in()
        stamp = stamp_to_ns(msg.header.stamp)
        try:
            mask = image_to_array(msg)
            if mask.ndim != 2 or mask.shape != (self.model.height, self.model.width):
                raise MessageError(
                    'expanded mask must be mono8 of the fisheye size '
                    f'{self.model.width}x{self.model.height}, got {msg.width}x{msg.height} '
                    f'{msg.encoding}')
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_FLOOR_MASK, str(err)),
                               topic=topics.FLOOR_EXPANDED_MASK)
            mask = None     # still answer this stamp, with an all-unknown grid
        self.pairing.add(stamp, mask)
        self._flush()

    def _flush(self) -> None:
        """Process every pending mask whose inputs are in, or whose wait is over."""
        for answer in self.pairing.poll().answers:
            if answer.waited_out:
                plane, obstacles = (answer.matches[name] is not None
                                    for name in ('plane', 'obstacles'))
                self.health.reject(
                    Failure(
                        Reason.INPUT_LATE,
                        f'mask {answer.stamp_ns} waited {self.p.input_wait_s} s '
                        f'for its plane ({plane}) and obstacles ({obstacles})')
                )
            self._publish(answer)
        self.health.set_values(self.pairing.counts())

    def _publish(self, answer: Answer[np.ndarray | None]) -> None:
        stamp, mask, plane, obstacle_points = (answer.stamp_ns, answer.capture,
                                               answer.get('plane'),
                                               answer.get('obstacles'))
        mask = np.zeros((self.model.height, self.model.width), np.uint8) if mask is None else mask
        result = compute_free_space(mask, plane, self.rig.T_fisheye_depth, self.model,
                                    obstacle_points,
                                    self.spec, options=self.options, drops=answer.get('drops'))
        header = make_header(stamp, topics.FOOTPRINT_FRAME)
        self.grid_pub.publish(grid_to_occupancy(result.cells, self.spec.resolution_m,
                                                self.spec.origin_xy, header))
        # REP 117 (free_space.free_space_scan): range_min is the wearer's own place.
        self.scan_pub.publish(ranges_to_scan(result.scan.ranges_m,
                                             math.radians(SCAN_ANGLE_MIN_DEG),
                                             math.radians(SCAN_ANGLE_INCREMENT_DEG),
                                             SCAN_RANGE_MAX_M, header,
                                             range_min=self.options.scan_start_m,
                                             intensities=result.scan.intensities))
        self.health.set_value('last_grid', result.reason or 'floor seen')
        self.health.frame_out(time.monotonic() - answer.arrived_s)


def _needs(mask: np.ndarray | None, _matches) -> tuple[str, ...]:
    """Tell what a mask waits for: its plane and obstacle points with floor, else nothing."""
    return ('plane', 'obstacles') if mask is not None and mask.any() else ()


def main(args=None) -> int:
    return run_node(FreeSpaceNode, args)


if __name__ == '__main__':
    sys.exit(main())
