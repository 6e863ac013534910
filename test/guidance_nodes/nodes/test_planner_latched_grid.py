# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A planner that joins late gets the latched /free_space/grid and plans through a doorway.

The planner is this file run as a script, in its own process: it subscribes (reliable +
transient local, as to map_server) only after free_space has published, receives the grid
that was sent before it existed, and searches a path (8-connected breadth-first) from the
wearer to the floor beyond a door; the test checks the path crosses the door's plane inside
its opening. Two scenes: a synthetic room with a doorway (free_space alone, fed by the test),
and the bundled door bag (floor_plane on its depth frame; as expanded mask the bag's true
floor mask, so the test is about free space and planning, not about floor expansion).
"""
from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import subprocess
import sys
import time

import numpy as np

QOS_DEPTH = 1
S = 1_000_000_000


# ----------------------------------------------------------------------------- the planner

def wavefront(free: np.ndarray, start: tuple[int, int], goal: np.ndarray) -> list[tuple[int, int]]:
    """Shortest 8-connected path of free cells from start to any goal cell; [] when none."""
    import cv2
    dist = np.full(free.shape, -1, np.int32)
    dist[start] = 0
    frontier = np.zeros(free.shape, np.uint8)
    frontier[start] = 1
    kernel = np.ones((3, 3), np.uint8)
    for step in range(1, free.size):
        grown = cv2.dilate(frontier, kernel).astype(bool) & free & (dist < 0)
        if not grown.any():
            return []
        dist[grown] = step
        frontier = grown.astype(np.uint8)
        reached = np.argwhere(grown & goal)
        if len(reached):
            break
    path = [tuple(reached[0])]
    while dist[path[-1]] > 0:   # walk back down the distances
        r, c = path[-1]
        window = dist[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2]
        dr, dc = np.argwhere(window == dist[r, c] - 1)[0]
        path.append((max(r - 1, 0) + int(dr), max(c - 1, 0) + int(dc)))
    return path[::-1]


def plan_through_door(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
                      door: tuple[float, float, float, float]) -> dict:
    """
    Plan from the free cell nearest the wearer to the floor 0.5 m beyond the door.

    The door is (x, y, yaw, width).
    """
    dx, dy, yaw, width = door
    rows, cols = cells.shape
    x = origin_xy[0] + (np.arange(cols) + 0.5) * resolution_m
    y = origin_xy[1] + (np.arange(rows) + 0.5) * resolution_m
    X, Y = np.meshgrid(x, y)
    along = (X - dx) * math.cos(yaw) + (Y - dy) * math.sin(yaw)        # through the door
    across = -(X - dx) * math.sin(yaw) + (Y - dy) * math.cos(yaw)
    free = cells == 0
    if not free.any():
        return {'found': False, 'reason': 'no free cell'}
    start = np.unravel_index(np.argmin(np.where(free, np.hypot(X - 0.5, Y), np.inf)), free.shape)
    path = wavefront(free, start, free & (along > 0.5) & (np.abs(across) < 3.0))
    if not path:
        return {'found': False, 'reason': 'no path', 'free_cells': int(free.sum())}
    a = np.array([along[p] for p in path])
    k = int(np.flatnonzero((a[:-1] <= 0) & (a[1:] > 0))[0])   # the step through the door's plane
    return {'found': True, 'length_m': len(path) * resolution_m,
            'cross_offset_m': float(across[path[k + 1]]),
            'start_xy': [float(X[start]), float(Y[start])],
            'path_xy': [[float(X[p]), float(Y[p])] for p in path]}


def planner_main(argv: list[str]) -> int:
    """Join the graph, take the latched grid, plan, print one JSON line."""
    import rclpy
    from nav_msgs.msg import OccupancyGrid
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from msg_adapters import occupancy_to_grid, stamp_to_ns
    parser = argparse.ArgumentParser()
    parser.add_argument('--door', type=float, nargs=4, required=True,
                        metavar=('X', 'Y', 'YAW', 'WIDTH'))
    parser.add_argument('--timeout', type=float, default=30.0)
    args = parser.parse_args(argv)
    rclpy.init()
    try:
        node = rclpy.create_node('late_planner')
        got = []
        qos = QoSProfile(depth=QOS_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(OccupancyGrid, '/free_space/grid', got.append, qos)
        deadline = time.monotonic() + args.timeout
        while not got and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
        if not got:
            print(json.dumps({'found': False, 'reason': 'no latched grid'}))
            return 2
        cells, resolution_m, origin_xy = occupancy_to_grid(got[-1])
        result = plan_through_door(np.array(cells), resolution_m, origin_xy, tuple(args.door))
        result['grid_stamp_ns'] = stamp_to_ns(got[-1].header.stamp)
        print(json.dumps(result))
        return 0 if result['found'] else 1
    finally:
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(planner_main(sys.argv[1:]))


# ----------------------------------------------------------------------------- the tests

import pytest  # noqa: E402  (the planner above runs without pytest)


def run_planner(door: tuple[float, float, float, float]) -> dict:
    proc = subprocess.run([sys.executable, __file__, '--door', *(str(v) for v in door)],
                          capture_output=True, text=True, timeout=90, env=dict(os.environ))
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith('{')]
    assert lines, (
        f'the planner printed no result (exit {proc.returncode}):'
        f' {proc.stdout}\n{proc.stderr[-2000:]}')
    return json.loads(lines[-1])


class Feeder:
    """Nodes under test as subprocesses and a test node publishing inputs and watching outputs."""

    def __init__(self, nodes: dict[str, list[str]]) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.procs = {name: subprocess.Popen([str(Path(sys.executable).parent / name),
                                              '--ros-args', *args],
                                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                             text=True,
                                             env=dict(os.environ))
                      for name, args in nodes.items()}
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('planner_test_feeder', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not predicate():
            for name, proc in self.procs.items():
                assert proc.poll() is None, f'{name} exited: {proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def send_until(self, send, predicate, *, tries: int = 20, wait_s: float = 3.0) -> None:
        """Send again until the answer comes (a reader may miss what came before it matched)."""
        for _ in range(tries):
            send()
            if self.spin_until(predicate, wait_s):
                return
        raise AssertionError('no answer from the nodes under test')

    def close(self) -> None:
        import rclpy
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        for proc in self.procs.values():
            proc.terminate()
            try:
                proc.communicate(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()


def _stamps(messages: list) -> set[int]:
    from msg_adapters import stamp_to_ns
    return {stamp_to_ns(m.header.stamp) for m in messages}


def _floor_grid_stamps(grids: list) -> set[int]:
    """
    Return the stamps of grids with free cells.

    A grid made while the plane was still on its way has none.
    """
    from msg_adapters import occupancy_to_grid, stamp_to_ns
    # Per message: several grids of one stamp may come (the first made before its plane arrived).
    return {stamp_to_ns(g.header.stamp) for g in grids
            if (np.asarray(occupancy_to_grid(g)[0]) == 0).any()}


def _watch_grids(feeder: 'Feeder') -> list:
    from nav_msgs.msg import OccupancyGrid
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    grids: list = []
    feeder.node.create_subscription(OccupancyGrid, '/free_space/grid', grids.append,
                                    QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
    return grids


def test_a_late_planner_finds_the_doorway_of_a_synthetic_room():
    from geometry_msgs.msg import TransformStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import Image, PointCloud2

    from guidance_nodes import paths, topics
    from guidance_nodes.geometry.camera_models import fisheye_model
    from guidance_nodes.geometry.floor_frame import (
        FloorPlane, footprint_transform, invert_transform,)
    from guidance_nodes.rig import load_rig
    from msg_adapters import array_to_image, make_header, matrix_to_transform, points_to_cloud

    rig = load_rig(paths.default_rig_file())
    model = fisheye_model(rig.fisheye)
    pitch = math.radians(45)
    T_depth_footprint = footprint_transform(FloorPlane(np.array([0.0, -math.cos(pitch),
                                                                 -math.sin(pitch)]), 1.3))
    # A room 4 m deep and 5 m wide; a wall at x = 4 with a 0.9 m doorway; a hall beyond it,
    # seen only through the doorway (a ray reaching floor beyond x = 4 must pass the opening).
    T = invert_transform(rig.T_fisheye_depth @ T_depth_footprint)
    rays, valid = model.pixel_rays()
    d = rays.reshape(-1, 3).astype(np.float64) @ T[:3, :3].T
    down = valid.ravel() & (d[:, 2] < -1e-6)
    t = -T[2, 3] / np.where(down, d[:, 2], -1.0)
    x, y = T[0, 3] + t * d[:, 0], T[1, 3] + t * d[:, 1]
    y_at_wall = T[1, 3] + (4.0 - T[0, 3]) / np.where(np.abs(d[:, 0]) > 1e-9, d[:, 0],
                                                     1e-9) * d[:, 1]
    room = (x > -1.0) & (x < 4.0) & (np.abs(y) < 2.5)
    hall = (x >= 4.0) & (x < 9.0) & (np.abs(y) < 3.0) & (np.abs(y_at_wall) < 0.45)
    mask = np.where(down & (room | hall), 255,
                    0).astype(np.uint8).reshape(model.height, model.width)

    feeder = Feeder({'free_space': []})
    try:
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        pubs = {name: feeder.node.create_publisher(cls, topic, reliable) for name, cls, topic in (
            ('plane', TransformStamped, topics.FLOOR_PLANE), ('obstacles', PointCloud2,
                                                              topics.OBSTACLE_POINTS),
            ('mask', Image, topics.FLOOR_EXPANDED_MASK))}
        grids = _watch_grids(feeder)
        stamp = 50 * S

        def send() -> None:
            header = make_header(stamp, topics.DEPTH_FRAME)
            pubs['plane'].publish(matrix_to_transform(T_depth_footprint, header,
                                                      topics.FOOTPRINT_FRAME))
            pubs['obstacles'].publish(points_to_cloud(np.zeros((0, 3)), header))
            pubs['mask'].publish(array_to_image(mask, 'mono8',
                                                make_header(stamp, topics.FISHEYE_FRAME)))
        assert feeder.spin_until(lambda: all(p.get_subscription_count() for p in pubs.values()),
                                 60.0)
        feeder.send_until(send, lambda: stamp in _floor_grid_stamps(grids))
        # the doorway's centre, x through it, width
        result = run_planner((4.0, 0.0, 0.0, 0.9))
    finally:
        feeder.close()
    assert result['found'], result
    assert result['grid_stamp_ns'] == stamp
    # The path keeps to the room's floor and the hall's, and goes through the doorway.
    x, y = np.array(result['path_xy']).T
    on_floor = ((x > -1.0) & (x < 4.0) & (np.abs(y) < 2.5)) | ((x >= 4.0) & (x < 9.0)
                                                               & (np.abs(y) < 3.0))
    assert on_floor.all(), np.array(result['path_xy'])[~on_floor]
    assert abs(result['cross_offset_m']) < 0.45, result
    assert 4.0 < result['length_m'] < 8.0


DOOR_BAG = 'door1_corridor_natural'


def _bag_capture(bag: Path) -> dict:
    """Read the last capture of the bag with an open door: depth, true mask, the door's pose."""
    from guidance_nodes.bag_reading import messages
    from msg_adapters import image_to_array, stamp_to_ns
    depth, masks, doors = {}, {}, {}
    for message in messages(bag, ('/depth/image_raw', '/ground_truth/fisheye_floor_mask',
                                  '/ground_truth/doors')):
        msg = message.msg
        if message.topic == '/ground_truth/doors':
            for marker in msg.markers:
                if marker.ns == 'door_open':
                    q, p = marker.pose.orientation, marker.pose.position
                    doors[stamp_to_ns(marker.header.stamp)] = (p.x, p.y, 2 * math.atan2(q.z, q.w),
                                                               marker.scale.y)
        else:
            store = depth if message.topic == '/depth/image_raw' else masks
            store[message.stamp_ns] = (np.array(image_to_array(msg)), msg.encoding)
    stamp = max(s for s in doors if s in depth and s in masks)
    return {'stamp': stamp, 'depth': depth[stamp], 'mask': masks[stamp][0], 'door': doors[stamp]}


def test_a_late_planner_finds_the_open_door_of_the_door_bag():
    from guidance_nodes import paths, topics
    bag = paths.bags_dir() / DOOR_BAG
    if not (bag / 'metadata.yaml').is_file():
        pytest.skip(f'the bundled door bag {bag} is not there')
    from geometry_msgs.msg import TransformStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import CameraInfo, Image

    from guidance_nodes.rig import load_rig
    from msg_adapters import array_to_image, camera_info_from_rig, make_header

    capture = _bag_capture(bag)
    rig = load_rig(bag / 'rig.yaml')
    rig_arg = ['-p', f'rig_file:={bag / "rig.yaml"}']
    feeder = Feeder({'floor_plane': rig_arg, 'free_space': rig_arg})
    try:
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        pubs = {name: feeder.node.create_publisher(cls, topic, reliable) for name, cls, topic in (
            ('depth', Image, topics.DEPTH_IMAGE), ('info', CameraInfo, topics.DEPTH_INFO),
            ('mask', Image, topics.FLOOR_EXPANDED_MASK))}
        planes: list = []
        feeder.node.create_subscription(TransformStamped, topics.FLOOR_PLANE, planes.append,
                                        reliable)
        grids = _watch_grids(feeder)
        stamp = capture['stamp']
        sent = [stamp]

        def send_depth() -> None:
            depth_header = make_header(sent[-1], rig.depth.frame_id)
            pubs['depth'].publish(array_to_image(capture['depth'][0], capture['depth'][1],
                                                 depth_header))
            pubs['info'].publish(camera_info_from_rig(rig.depth, depth_header))

        def send_mask() -> None:
            pubs['mask'].publish(array_to_image(capture['mask'], 'mono8',
                                                make_header(sent[-1], rig.fisheye.frame_id)))

        def send_capture_again() -> None:
            # Under a new stamp each time, 1 ms on (a repeated stamp is refused as a duplicate, so
            # a plane free_space missed before it matched floor_plane never came again: a CI run
            # failed so). The scene's pose is the capture's.
            sent.append(sent[-1] + 1_000_000)
            send_depth()
            send_mask()
        # camera_info is sent as a driver does; nobody needs it
        listened = (pubs['depth'], pubs['mask'])
        assert feeder.spin_until(lambda: all(p.get_subscription_count() for p in listened), 60.0)
        # floor_plane found the floor
        feeder.send_until(send_depth, lambda: stamp in _stamps(planes))
        # free_space may have matched floor_plane after that plane went out: send both again.
        feeder.send_until(send_capture_again, lambda: sent[-1] in _floor_grid_stamps(grids))
        result = run_planner(capture['door'])
    finally:
        feeder.close()
    assert result['found'], result
    assert result['grid_stamp_ns'] == sent[-1]
    half_width = capture['door'][3] / 2
    assert abs(result['cross_offset_m']) < half_width, result
    # Every step of the path is on walkable floor of the simulated scene (within a cell and the
    # plane's error).
    walkable = _walkable_near(bag, stamp, np.array(result['path_xy']), 0.06)
    assert walkable.all(), np.array(result['path_xy'])[~walkable]


def _walkable_near(bag: Path, stamp_ns: int, xy_footprint: np.ndarray,
                   slack_m: float) -> np.ndarray:
    """
    Tell whether each user_footprint point is within slack_m of walkable floor.

    Walkable floor of the bag's simulated scene.
    """
    from guidance_nodes.bag_reading import bag_info
    from guidance_nodes.geometry.floor_frame import transform_points
    from guidance_nodes.sim import truth
    from guidance_nodes.sim.cases import get_case
    from guidance_nodes.sim.generate import build_world
    world = build_world(get_case(bag_info(bag).custom_data['guidance_sim.case']))
    _T, T_world_footprint = truth.footprint_in_world(world.pose_at(stamp_ns).T_world_depth)
    xy = transform_points(T_world_footprint, np.column_stack([xy_footprint,
                                                              np.zeros(len(xy_footprint))]))[:, :2]
    near = np.zeros(len(xy), bool)
    for dx, dy in [(0, 0)] + [(slack_m * math.cos(a), slack_m * math.sin(a)) for a in np.arange(8)
                              * math.pi / 4]:
        near |= truth.walkable_xy(world.scene, xy + [dx, dy])
    return near
