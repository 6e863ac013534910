"""guidance: /free_space/grid -> /guidance/sectors (5-beam LaserScan) and /guidance/command (String).

Every grid yields one sectors scan stamped by it (a malformed grid gives all zeros: nothing
is known to be free). The command is published when it changes or is due again. Parameters:
VoiceOptions (a change starts a new commander: the next grid's command is said at once).
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

from guidance_nodes import topics
from guidance_nodes.free_space import GridSpec
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.sectors import (RANGE_MAX_M, SECTOR_ANGLE_INCREMENT_DEG, SECTOR_ANGLE_MIN_DEG,
                                    SECTOR_NAMES, sector_free_distances)
from guidance_nodes.voice_command import VoiceCommander, VoiceOptions
from msg_adapters import MessageError, make_header, occupancy_to_grid, ranges_to_scan, stamp_to_ns

# The grid is latched by its publisher; take it the same way (a late start still gets the last
# grid) but keep a few, so that no grid of a burst goes unanswered.
GRID_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=5, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class GuidanceNode(Node):
    NODE_NAME = 'guidance'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self._use(declare_options(self, VoiceOptions(), on_change=self._use))
        self.health = NodeHealth(self, 'sectors')
        self.sectors_pub = self.create_publisher(LaserScan, topics.GUIDANCE_SECTORS, STREAM_QOS)
        self.command_pub = self.create_publisher(String, topics.GUIDANCE_COMMAND, STREAM_QOS)
        self.create_subscription(OccupancyGrid, topics.FREE_SPACE_GRID, self._on_grid, GRID_QOS)
        # Build the strip tables of the default grid now, not on the first frame (~0.3 s).
        spec = GridSpec()
        sector_free_distances(np.zeros(spec.shape, np.int8), spec.resolution_m, spec.origin_xy)

    def _use(self, options: VoiceOptions) -> None:
        self.commander = VoiceCommander(options=options)

    def _on_grid(self, msg: OccupancyGrid) -> None:
        started = time.monotonic()
        self.health.frame_in()
        stamp = stamp_to_ns(msg.header.stamp)
        try:
            if msg.header.frame_id != topics.FOOTPRINT_FRAME:
                raise MessageError(f'grid frame is {msg.header.frame_id!r}, not {topics.FOOTPRINT_FRAME}')
            cells, resolution_m, origin_xy = occupancy_to_grid(msg)
            distances = sector_free_distances(cells, resolution_m, origin_xy)
        except MessageError as err:
            self.health.reject(f'bad /free_space/grid: {err}')
            distances = None
        header = make_header(stamp, topics.FOOTPRINT_FRAME)
        ranges = np.zeros(len(SECTOR_NAMES)) if distances is None else distances
        self.sectors_pub.publish(ranges_to_scan(ranges, math.radians(SECTOR_ANGLE_MIN_DEG),
                                                math.radians(SECTOR_ANGLE_INCREMENT_DEG), RANGE_MAX_M, header))
        if distances is not None:
            command = self.commander.update(distances, stamp)
            if command is not None:
                self.command_pub.publish(String(data=command))
            self.health.set_value('command', self.commander.current)
        self.health.frame_out(time.monotonic() - started)


def main(args=None) -> int:
    return run_node(GuidanceNode, args)


if __name__ == '__main__':
    sys.exit(main())
