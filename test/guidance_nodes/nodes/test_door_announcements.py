# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
door_detection and guidance as real processes over real DDS.

A door verified in consecutive captures is published and announced once, after the command about a
way blocked within 1 m.

The test process plays floor_plane, floor_expansion and the fisheye driver for door_detection
(the synthetic room of the door tests: a closed door ahead at 3.06 m, an open one to the left at
2.89 m) and free_space for guidance (a grid with a wall 0.8 m ahead: 'Stop, Front 1, ...').
"""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

from geometry_msgs.msg import PoseArray
from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.free_space import GridSpec
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.rig import save_rig
from msg_adapters import array_to_image
from msg_adapters import grid_to_occupancy
from msg_adapters import make_header
from msg_adapters import matrix_to_transform
from msg_adapters import stamp_to_ns
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'doors'))
import door_scenes as synthetic  # noqa: E402, I100  (a sibling helper, after its sys.path line)

RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
STAMP0 = 1_700_000_900_000_000_000
PERIOD_NS = 200_000_000
CAPTURES = 6


def blocked_grid() -> np.ndarray:
    """Free floor with a wall 0.8 m ahead across the front."""
    spec = GridSpec()
    cells = np.zeros(spec.shape, np.int8)
    column = int(round((0.8 - spec.origin_xy[0]) / spec.resolution_m))
    rows = slice(int(round((-3.0 - spec.origin_xy[1]) / spec.resolution_m)),
                 int(round((3.0 - spec.origin_xy[1]) / spec.resolution_m)))
    cells[rows, column:column + 2] = 100
    return cells


class Pair:
    """door_detection and guidance (subprocesses) and a node that feeds and watches them."""

    def __init__(self, rig_file: Path) -> None:
        bin_dir = Path(sys.executable).parent
        self.procs = [subprocess.Popen(
            [str(bin_dir / name), '--ros-args', '--params-file',
             str(paths.config_dir() / f'{name}.yaml'), *args],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
            for name, args in (('door_detection', ('-p', f'rig_file:={rig_file}', '-p',
                                                   'input_wait_s:=10.0')),
                               ('guidance', ()))]
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('door_announcement_test', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        pub = self.node.create_publisher
        self.pubs = {'image': pub(Image, topics.FISHEYE_IMAGE, RELIABLE),
                     'plane': pub(TransformStamped, topics.FLOOR_PLANE, RELIABLE),
                     'mask': pub(Image, topics.FLOOR_EXPANDED_MASK, RELIABLE),
                     # as free_space: latched
                     'grid': pub(OccupancyGrid, topics.FREE_SPACE_GRID, LATCHED)}
        self.poses: dict[int, PoseArray] = {}
        self.markers: dict[int, MarkerArray] = {}
        self.sectors: set[int] = set()
        self.commands: list[str] = []
        sub = self.node.create_subscription
        sub(PoseArray, topics.DOOR_POSES,
            lambda m: self.poses.setdefault(stamp_to_ns(m.header.stamp), m), RELIABLE)
        sub(MarkerArray, topics.DOOR_MARKERS,
            lambda m: self.markers.setdefault(stamp_to_ns(m.markers[0].header.stamp), m), RELIABLE)
        sub(LaserScan, topics.GUIDANCE_SECTORS,
            lambda m: self.sectors.add(stamp_to_ns(m.header.stamp)), RELIABLE)
        sub(String, topics.GUIDANCE_COMMAND, lambda m: self.commands.append(m.data), RELIABLE)

    def spin_until(self, predicate, timeout_s: float = 30.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            for proc in self.procs:
                assert proc.poll() is None, f'{proc.args[0]} exited: {proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def capture(self, stamp_ns: int, img: np.ndarray, mask: np.ndarray, grid: np.ndarray) -> None:
        fisheye = make_header(stamp_ns, topics.FISHEYE_FRAME)
        self.pubs['image'].publish(array_to_image(img, 'bgr8', fisheye))
        depth = make_header(stamp_ns, topics.DEPTH_FRAME)
        T = footprint_transform(synthetic.PLANE)
        self.pubs['plane'].publish(matrix_to_transform(T, depth, topics.FOOTPRINT_FRAME))
        self.pubs['mask'].publish(array_to_image(mask, 'mono8', fisheye))
        spec = GridSpec()
        self.pubs['grid'].publish(grid_to_occupancy(grid, spec.resolution_m, spec.origin_xy,
                                                    make_header(stamp_ns, topics.FOOTPRINT_FRAME)))

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        for proc in self.procs:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()


@pytest.fixture(scope='module')
def pair(tmp_path_factory):
    rig_file = tmp_path_factory.mktemp('rig') / 'rig.yaml'
    save_rig(synthetic.RIG, rig_file)
    p = Pair(rig_file)
    try:
        assert p.spin_until(lambda: all(x.get_subscription_count() > 0 for x in p.pubs.values())
                            and p.node.count_publishers(topics.GUIDANCE_COMMAND) > 0
                            and p.node.count_publishers(topics.DOOR_MARKERS) > 0,
                            60.0), 'nodes did not come up'
        # A writer can see a reader before the reader sees it (and a volatile reader loses what
        # came before): warm up with captures without floor under a free grid until one makes the
        # round trip.
        free = np.zeros(GridSpec().shape, np.int8)
        blank = np.zeros((synthetic.RIG.fisheye.height, synthetic.RIG.fisheye.width), np.uint8)
        image = np.zeros((*blank.shape, 3), np.uint8)
        for i in range(1, 30):
            stamp = STAMP0 - 10_000_000_000 + i * PERIOD_NS
            p.capture(stamp, image, blank, free)
            if p.spin_until(lambda: stamp in p.markers and stamp in p.sectors and p.commands, 3.0):
                break
        else:
            raise AssertionError('no capture made the round trip')
        p.commands.clear()
        yield p
    finally:
        p.close()


def test_a_door_verified_in_consecutive_captures_is_published_and_announced_once(pair):
    scene, _truth = synthetic.doors_scene()
    img, mask = synthetic.render(scene, synthetic.RIG, synthetic.PLANE)
    grid = blocked_grid()
    stamps = [STAMP0 + k * PERIOD_NS for k in range(CAPTURES)]
    for stamp in stamps:    # one capture after the other, as lockstep replay does
        pair.capture(stamp, img, mask, grid)
        assert pair.spin_until(lambda: stamp in pair.markers
                               and stamp in pair.sectors), f'no answer to {stamp}'
    assert pair.spin_until(lambda: sum(c.startswith('Door') for c in pair.commands) >= 2,
                           10.0), pair.commands
    assert [len(pair.poses[s].poses) for s in stamps] == [0] + [2] * (CAPTURES - 1)
    doors = [c for c in pair.commands if c.startswith('Door')]
    assert sorted(doors) == ['Door Front 7', 'Door Left 3'], pair.commands       # once each
    # The blocked way was said at the first grid, and is said again (not due for 3 s) right before
    # the doors.
    first = pair.commands.index(doors[0])
    assert (
        pair.commands[0].startswith('Stop, Front 1')
        and pair.commands[:first] == [pair.commands[0]] * 2
    ), pair.commands
