# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance.

/free_space/grid (+ /doors/markers) -> /guidance/sectors (5-beam LaserScan) and /guidance/command.

Every grid yields one sectors scan stamped by it (a grid without floor, or a malformed one,
gives all zeros: nothing is known to be free, and the command says no floor is seen). The
command is published when it changes or is due again. Parameters:
VoiceOptions (a change starts a new commander: the next grid's command is said at once).

Doors: the newest /doors/markers message (confirmed doors, each marker id a track id) is used
once, at the next grid: a door newly within 7 m is announced once after that grid's command,
and after a command about a way blocked within 1 m (door_announcer.spoken_commands). The doors
are not paired with the grid by stamp: door_detection is a side branch that answers at most
7.5 captures a second and skips captures when behind, so waiting for its answer would hold
up the sectors (the critical path) and find none for half the captures of a 15 Hz camera; the
door is said one capture later at most. Doors older than DOORS_MAX_AGE_S are not announced.
"""
from __future__ import annotations

import math
import sys
import time

from guidance_nodes import topics
from guidance_nodes.door_announcer import DoorAnnouncer
from guidance_nodes.door_announcer import DoorSighting
from guidance_nodes.door_announcer import spoken_commands
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.free_space import GridSpec
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.sectors import RANGE_MAX_M
from guidance_nodes.sectors import SECTOR_ANGLE_INCREMENT_DEG
from guidance_nodes.sectors import SECTOR_ANGLE_MIN_DEG
from guidance_nodes.sectors import sector_free_distances
from guidance_nodes.sectors import SECTOR_NAMES
from guidance_nodes.voice_command import VoiceCommander
from guidance_nodes.voice_command import VoiceOptions
from msg_adapters import make_header
from msg_adapters import marker_array_cubes
from msg_adapters import MessageError
from msg_adapters import occupancy_to_grid
from msg_adapters import ranges_to_scan
from msg_adapters import stamp_to_ns
from nav_msgs.msg import OccupancyGrid
import numpy as np
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

# The grid is latched by its publisher; take it the same way (a late start still gets the last
# grid) but keep a few, so that no grid of a burst goes unanswered.
GRID_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=5, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# doors of a capture this much older (or newer) than the grid are not announced
DOORS_MAX_AGE_S = 1.0


class GuidanceNode(Node):
    NODE_NAME = 'guidance'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self._use(declare_options(self, VoiceOptions(), on_change=self._use))
        self.health = NodeHealth(self, 'sectors')
        rel = topics.relative
        self.sectors_pub = self.create_publisher(LaserScan, rel(topics.GUIDANCE_SECTORS),
                                                 STREAM_QOS)
        self.command_pub = self.create_publisher(String, rel(topics.GUIDANCE_COMMAND), STREAM_QOS)
        self.create_subscription(OccupancyGrid, rel(topics.FREE_SPACE_GRID), self._on_grid,
                                 GRID_QOS)
        self.create_subscription(MarkerArray, rel(topics.DOOR_MARKERS), self._on_doors, STREAM_QOS)
        # the newest doors not yet used, by stamp
        self._doors: tuple[int, list[DoorSighting]] | None = None
        # Build the strip tables of the default grid now, not on the first frame (~0.3 s).
        spec = GridSpec()
        sector_free_distances(np.zeros(spec.shape, np.int8), spec.resolution_m, spec.origin_xy)

    def _use(self, options: VoiceOptions) -> None:
        self.commander = VoiceCommander(options=options)
        self.announcer = DoorAnnouncer(options=options)

    def _on_doors(self, msg: MarkerArray) -> None:
        try:
            self._doors = door_sightings(msg)
        except (MessageError, ValueError) as err:
            self.health.reject(Failure(Reason.BAD_MESSAGE, str(err)), topic=topics.DOOR_MARKERS)

    def _on_grid(self, msg: OccupancyGrid) -> None:
        started = time.monotonic()
        self.health.frame_in()
        stamp = stamp_to_ns(msg.header.stamp)
        try:
            if msg.header.frame_id != topics.FOOTPRINT_FRAME:
                raise MessageError(
                    f'grid frame is {msg.header.frame_id!r}, not {topics.FOOTPRINT_FRAME}'
                )
            cells, resolution_m, origin_xy = occupancy_to_grid(msg)
            distances = sector_free_distances(cells, resolution_m, origin_xy)
        except MessageError as err:
            self.health.reject(Failure(Reason.BAD_MESSAGE, str(err)), topic=topics.FREE_SPACE_GRID)
            distances = None
        header = make_header(stamp, topics.FOOTPRINT_FRAME)
        ranges = np.zeros(len(SECTOR_NAMES)) if distances is None else distances
        self.sectors_pub.publish(ranges_to_scan(ranges, math.radians(SECTOR_ANGLE_MIN_DEG),
                                                math.radians(SECTOR_ANGLE_INCREMENT_DEG),
                                                RANGE_MAX_M, header))
        # A bad grid shows no floor (ranges 0): the command says 'no floor seen'.
        for text in spoken_commands(self.commander, self.announcer, ranges,
                                    self._fresh_doors(stamp), stamp):
            self.command_pub.publish(String(data=text))
        self.health.set_value('command', self.commander.current)
        self.health.frame_out(time.monotonic() - started)

    def _fresh_doors(self, stamp_ns: int) -> list[DoorSighting]:
        """Take the newest doors, once, when captured within DOORS_MAX_AGE_S of the grid."""
        doors, self._doors = self._doors, None
        if doors is None or abs(doors[0] - stamp_ns) > DOORS_MAX_AGE_S * 1e9:
            return []
        return doors[1]


def door_sightings(msg) -> tuple[int, list[DoorSighting]]:
    """(stamp_ns, doors) of a /doors/markers MarkerArray: its CUBEs after the last DELETEALL."""
    stamp, cubes = marker_array_cubes(msg)
    return stamp, [DoorSighting(c.marker_id, float(c.pose[0, 3]), float(c.pose[1, 3]))
                   for c in cubes]


def main(args=None) -> int:
    return run_node(GuidanceNode, args)


if __name__ == '__main__':
    sys.exit(main())
