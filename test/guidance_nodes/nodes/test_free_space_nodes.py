# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
free_space, guidance, overlay and speech as real processes over real DDS.

The test process plays the upstream nodes (plane, obstacles, expanded mask, fisheye image,
door markers) for a synthetic capture of a room, and checks what comes out: one grid and scan per
mask stamped by it, the sectors and a spoken command, the overlay picture, a WAV file; and
that bad input is reported on /diagnostics while the nodes keep answering.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
import subprocess
import sys
import time
import wave

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.doors.detector import Door
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.floor_frame import footprint_transform
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.geometry.floor_frame import transform_points
from guidance_nodes.nodes.door_detection_node import door_markers
from guidance_nodes.overlay import DOOR_BGR
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import rig_from_dict
from guidance_nodes.rig import rig_to_dict
from guidance_nodes.rig import save_rig
from guidance_nodes.voice_command import NO_FLOOR_COMMAND
from msg_adapters import array_to_image
from msg_adapters import bgr_to_compressed
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import matrix_to_transform
from msg_adapters import occupancy_to_grid
from msg_adapters import points_to_cloud
from msg_adapters import scan_to_ranges
from msg_adapters import stamp_to_ns
from nav_msgs.msg import OccupancyGrid
from node_feeder import node_argv
from node_feeder import NodeFeeder
from node_feeder import NodeProcesses
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

RIG = load_rig(paths.default_rig_file())
MODEL = fisheye_model(RIG.fisheye)
PITCH = math.radians(45)
PLANE = FloorPlane(np.array([0.0, -math.cos(PITCH), -math.sin(PITCH)]), 1.3)
T_DEPTH_FOOTPRINT = footprint_transform(PLANE)
RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
NODES = ('free_space', 'guidance', 'overlay', 'speech')
# Generous waits: a late DDS repair (large messages on a loaded machine) must not change what is
# tested.
NODE_ARGS = {'free_space': ('-p', 'input_wait_s:=3.0'),
             'overlay': ('-p', 'doors_wait_s:=0.5', '-p', 'image_wait_s:=10.0')}
S = 1_000_000_000
DOOR = Door((8.0, 0.0, 0.0), 0.0, 1.8, 2.0, 0.1, 1.0)


def room_mask() -> np.ndarray:
    """
    Return the mono8 fisheye mask of a floor from 1 m behind to 6 m ahead, 2 m to each side.

    The rays cast onto the plane.
    """
    T_footprint_fisheye = invert_transform(RIG.T_fisheye_depth @ T_DEPTH_FOOTPRINT)
    rays, valid = MODEL.pixel_rays()
    d = rays.reshape(-1, 3).astype(np.float64) @ T_footprint_fisheye[:3, :3].T
    o = T_footprint_fisheye[:3, 3]
    down = valid.ravel() & (d[:, 2] < -1e-6)
    t = -o[2] / np.where(down, d[:, 2], -1.0)
    x, y = o[0] + t * d[:, 0], o[1] + t * d[:, 1]
    floor = down & (x > -1.0) & (x < 6.0) & (np.abs(y) < 2.0)
    return np.where(floor, 255, 0).astype(np.uint8).reshape(MODEL.height, MODEL.width)


def room_sectors_m() -> np.ndarray:
    """
    Return the room's true sector distances [Right .. Left] by the simulator's truth.

    Not by the graph's code.
    """
    from guidance_nodes.sim import truth
    resolution_m, reach_m = truth.GRID_RESOLUTION_M, truth.RANGE_CAP_M + 0.5
    shape = (int(round(2 * reach_m / resolution_m)) + 1, int(round((reach_m
                                                                    + 0.5) / resolution_m)))
    x, y = truth.FreeGrid(np.zeros(shape, bool), resolution_m, (-0.5, -reach_m)).cell_centres()
    post = (np.abs(x - 2.025) < 0.025) & (np.abs(y - 1.025) < 0.025)      # the obstacle's cell
    free = (x > -1.0) & (x < 6.0) & (np.abs(y) < 2.0) & ~post
    return truth.sector_distances(truth.FreeGrid(free, resolution_m, (-0.5, -reach_m)))


def entry_point(name: str) -> str:
    return str(Path(sys.executable).parent / name)


class Graph(NodeProcesses):
    """The four nodes under test (subprocesses) and a test node that feeds and watches them."""

    def __init__(self, wav_dir: Path) -> None:
        super().__init__({name: node_argv(name, *NODE_ARGS.get(name, ()),
                                          *(['-p', f'wav_dir:={wav_dir}'] if name == 'speech'
                                            else []))
                          for name in NODES}, test_node='free_space_test_feeder')
        self.wav_dir = wav_dir
        pub = self.node.create_publisher
        self.pubs = {
            'plane': pub(TransformStamped, topics.FLOOR_PLANE, RELIABLE),
            'obstacles': pub(PointCloud2, topics.OBSTACLE_POINTS, RELIABLE),
            'mask': pub(Image, topics.FLOOR_EXPANDED_MASK, RELIABLE),
            'image': pub(CompressedImage, topics.FISHEYE_COMPRESSED, RELIABLE),
            'doors': pub(MarkerArray, topics.DOOR_MARKERS, RELIABLE)}
        self.got: dict[str, list] = {k: [] for k in ('grid', 'scan', 'sectors', 'command',
                                                     'overlay', 'diag')}
        sub = self.node.create_subscription
        sub(OccupancyGrid, topics.FREE_SPACE_GRID, self.got['grid'].append, LATCHED)
        sub(LaserScan, topics.FREE_SPACE_SCAN, self.got['scan'].append, RELIABLE)
        sub(LaserScan, topics.GUIDANCE_SECTORS, self.got['sectors'].append, RELIABLE)
        sub(String, topics.GUIDANCE_COMMAND, self.got['command'].append, RELIABLE)
        sub(Image, topics.GUIDANCE_OVERLAY, self.got['overlay'].append, RELIABLE)
        sub(DiagnosticArray, topics.DIAGNOSTICS, self.got['diag'].append, RELIABLE)

    def spin_until(self, predicate, timeout_s: float = 30.0) -> bool:
        return super().spin_until(predicate, timeout_s)

    def wait_connected(self) -> None:
        ok = self.spin_until(lambda: all(p.get_subscription_count() > 0
                                         for p in self.pubs.values())
                             and self.node.count_publishers(topics.GUIDANCE_OVERLAY) > 0
                             and self.node.count_publishers(topics.GUIDANCE_SECTORS) > 0
                             # speech reads the commands too (a loaded run: the only one missed)
                             and self.node.count_subscribers(topics.GUIDANCE_COMMAND) >= 2, 60.0)
        assert ok, 'the nodes under test did not come up'
        # A writer can see a reader before the reader sees the writer, and a volatile reader loses
        # what came before: warm up with captures until one makes the whole round trip.
        for i in range(1, 30):
            self.capture(i * S, mask=room_mask())
            if self.spin_until(lambda: i * S in self.stamps('overlay'), 3.0):
                break
        else:
            raise AssertionError(f'no capture made the round trip: {self.last_diagnostics()}')
        for received in self.got.values():
            received.clear()

    def capture(self, stamp_ns: int, *, mask: np.ndarray, plane: bool = True,
                doors: bool = True) -> None:
        """One capture as the upstream nodes send it: plane and obstacles, then mask, doors."""
        depth_header = make_header(stamp_ns, topics.DEPTH_FRAME)
        fisheye_header = make_header(stamp_ns, topics.FISHEYE_FRAME)
        image = np.full((MODEL.height, MODEL.width, 3), (150, 160, 170), np.uint8)
        # as a camera sends it: small
        self.pubs['image'].publish(bgr_to_compressed(image, fisheye_header))
        if plane:
            self.pubs['plane'].publish(matrix_to_transform(T_DEPTH_FOOTPRINT, depth_header,
                                                           topics.FOOTPRINT_FRAME))
        # A post 0.5 m high at (2, 1) in user_footprint (in the middle of a cell), sent in the
        # depth frame.
        post = np.array([[2.025, 1.025, h] for h in (0.2, 0.35, 0.5)])
        self.pubs['obstacles'].publish(points_to_cloud(transform_points(T_DEPTH_FOOTPRINT, post),
                                                       depth_header))
        self.pubs['mask'].publish(array_to_image(mask, 'mono8', fisheye_header))
        if doors:
            # A double door straight ahead, beyond the 7 m within which guidance announces doors
            # (the commands asserted here are the sectors' own).
            self.pubs['doors'].publish(door_markers([DOOR], make_header(stamp_ns,
                                                                        topics.FOOTPRINT_FRAME)))

    def last_diagnostics(self) -> dict[str, str]:
        """Each node's last status message and values, for failure messages."""
        last = {}
        for d in self.got['diag']:
            for st in d.status:
                last[st.name] = f'{st.message} ' + ' '.join(f'{kv.key}={kv.value}'
                                                            for kv in st.values)
        return last


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    g = Graph(tmp_path_factory.mktemp('wav'))
    try:
        g.wait_connected()
        yield g
    finally:
        logs = g.close()
        for name, code in ((n, p.returncode) for n, p in g.procs.items()):
            assert code in (0, -15), f'{name} ended with {code}: {logs[name][-2000:]}'


def test_one_capture_gives_grid_scan_sectors_command_overlay_and_speech(graph):
    stamp = 100 * S
    graph.capture(stamp, mask=room_mask())
    assert graph.spin_until(lambda: stamp in graph.stamps('overlay') and graph.got['command']), \
        f'outputs: { {k: len(v) for k, v in graph.got.items()} }; {graph.last_diagnostics()}'
    grid = next(m for m in graph.got['grid'] if stamp_to_ns(m.header.stamp) == stamp)
    cells, resolution_m, origin_xy = occupancy_to_grid(grid)
    # float32 in the message
    assert grid.header.frame_id == 'user_footprint' and resolution_m <= 0.05 + 1e-9
    assert origin_xy[0] + cells.shape[1] * resolution_m >= 15 and origin_xy[1] <= -10
    x0, y0 = origin_xy

    def col(x):
        return int((x - x0) / resolution_m)

    def row(y):
        return int((y - y0) / resolution_m)

    assert cells[row(0.0), col(1.0)] == 0 and cells[row(1.5),
                                                    col(5.0)] == 0, graph.last_diagnostics()
    # the depth obstacle
    assert cells[row(1.025), col(2.025)] == 100, graph.last_diagnostics()
    # Where the floor ends (6 m, give or take a pixel's footprint there) is occupied; beyond,
    # unknown.
    assert 100 in cells[row(0.0), col(5.9):col(6.15)] and cells[row(0.0), col(9.0)] == -1
    scan = next(m for m in graph.got['scan'] if stamp_to_ns(m.header.stamp) == stamp)
    assert len(scan.ranges) == 181 and scan.header.frame_id == 'user_footprint'
    assert math.isclose(scan.angle_min, -math.pi / 2,
                        abs_tol=1e-6) and math.isclose(scan.angle_max, math.pi / 2, abs_tol=1e-6)
    # REP 117: range_min is the wearer's own place; straight on, the ray ends at the room's end
    # wall (a hit).
    assert math.isclose(scan.range_min, 0.3, abs_tol=1e-6) and scan.range_max == 20.0
    assert scan.ranges[90] == pytest.approx(6.0, abs=0.15) and scan.intensities[90] == 1.0
    sectors = next(m for m in graph.got['sectors'] if stamp_to_ns(m.header.stamp) == stamp)
    assert len(sectors.ranges) == 5 and sectors.header.frame_id == 'user_footprint'
    assert math.isclose(sectors.angle_min, math.radians(-72), abs_tol=1e-6)
    assert math.isclose(sectors.angle_increment, math.radians(36), abs_tol=1e-6)
    # The room's geometry: Left and Right end at its side walls (2.2 m out at the wedges' edges),
    # Front-right and Front at its end wall (5.4 and 6.1 m), Front-left at the post (2.96 m).
    # Within two cells (the floor's edge in the mask is a pixel's footprint there).
    np.testing.assert_allclose(scan_to_ranges(sectors), room_sectors_m(), atol=0.1)
    # the farthest way
    assert graph.got['command'][-1].data == 'Front 7', graph.got['command'][-1].data
    overlay = next(m for m in graph.got['overlay'] if stamp_to_ns(m.header.stamp) == stamp)
    # The picture may be scaled down (overlay's output_scale), never distorted or enlarged.
    assert overlay.encoding == 'bgr8' and 160 <= overlay.width <= MODEL.width
    assert abs(overlay.height / overlay.width - MODEL.height / MODEL.width) < 0.01
    picture = image_to_array(overlay)
    # drawn on, not blank; the door drawn (anti-aliased in a reduced picture: near its colour)
    assert picture.std() > 5
    assert (np.abs(picture.astype(int) - DOOR_BGR).max(axis=-1) <= 60).sum() > 100
    assert graph.spin_until(lambda: list(graph.wav_dir.glob('*.wav')), 30.0), 'no WAV file written'
    wav = sorted(graph.wav_dir.glob('*.wav'))[0]
    assert graph.spin_until(lambda: _wav_seconds(wav) > 0.3, 10.0)


def _wav_seconds(path: Path) -> float:
    try:
        with wave.open(str(path)) as w:
            return w.getnframes() / w.getframerate()
    except (EOFError, wave.Error):
        return 0.0   # still being written


def test_every_mask_is_answered_even_without_floor_or_plane(graph):
    stamps = [200 * S, 201 * S]
    graph.capture(stamps[0], mask=np.zeros((MODEL.height, MODEL.width), np.uint8), plane=False)
    # the plane never comes
    graph.capture(stamps[1], mask=room_mask(), plane=False, doors=False)
    assert graph.spin_until(lambda: set(stamps) <= set(graph.stamps('sectors'))
                            and set(stamps) <= set(graph.stamps('overlay')), 30.0)
    for stamp in stamps:
        grid = next(m for m in graph.got['grid'] if stamp_to_ns(m.header.stamp) == stamp)
        cells, _res, _origin = occupancy_to_grid(grid)
        assert (cells == -1).all()
        sectors = next(m for m in graph.got['sectors'] if stamp_to_ns(m.header.stamp) == stamp)
        assert list(scan_to_ranges(sectors)) == [0.0] * 5       # no floor: 0 in every sector
        scan = next(m for m in graph.got['scan'] if stamp_to_ns(m.header.stamp) == stamp)
        # REP 117: no floor information, no measurement
        assert np.isnan(scan_to_ranges(scan)).all()
    assert (
        graph.stamps('scan').count(stamps[0]) == 1 and graph.stamps('grid').count(stamps[1]) == 1
    )
    # Guidance does not know where to go, and says so (never a free direction).
    assert graph.spin_until(lambda: graph.got['command']
                            and graph.got['command'][-1].data == NO_FLOOR_COMMAND, 10.0), \
        [m.data for m in graph.got['command']]


def test_a_malformed_mask_is_reported_and_the_node_keeps_going(graph):
    bad, good = 300 * S, 301 * S
    graph.capture(bad, mask=np.zeros((10, 10), np.uint8))
    graph.capture(good, mask=room_mask())
    # the grid comes on a topic of its own: waiting for the sectors alone once found none yet
    assert graph.spin_until(lambda: {bad, good} <= set(graph.stamps('sectors'))
                            and good in graph.stamps('grid'), 30.0)
    cells, _res, _origin = occupancy_to_grid(next(m for m in graph.got['grid']
                                                  if stamp_to_ns(m.header.stamp) == good))
    assert (cells == 0).sum() > 1000, graph.last_diagnostics()

    def reported() -> bool:
        return any(s.name.startswith('free_space')
                   and 'expanded mask' in ''.join(kv.value for kv in s.values)
                   for d in graph.got['diag'] for s in d.status)
    assert graph.spin_until(reported, 10.0), 'the bad mask was not reported on /diagnostics'


def test_guidance_answers_a_malformed_grid_with_zeros_and_says_why(graph):
    stamp = 400 * S
    grid = OccupancyGrid()
    grid.header = make_header(stamp, 'user_footprint')
    grid.info.resolution, grid.info.width, grid.info.height = 0.05, 10, 10
    grid.data = [0] * 50                                       # half the cells are missing
    pub = graph.node.create_publisher(OccupancyGrid, topics.FREE_SPACE_GRID, LATCHED)
    try:
        assert graph.spin_until(lambda: graph.node.count_subscribers(topics.FREE_SPACE_GRID) >= 2,
                                20.0)
        pub.publish(grid)
        assert graph.spin_until(lambda: stamp in graph.stamps('sectors'), 20.0)
        sectors = next(m for m in graph.got['sectors'] if stamp_to_ns(m.header.stamp) == stamp)
        assert list(scan_to_ranges(sectors)) == [0.0] * 5       # nothing is known to be free

        def reported() -> bool:
            return any(s.name.startswith('guidance') and 'bad /free_space/grid' in s.message
                       for d in graph.got['diag'] for s in d.status)
        assert graph.spin_until(reported, 10.0), graph.last_diagnostics()
    finally:
        graph.node.destroy_publisher(pub)


def test_speech_without_espeak_says_so_once_and_stays_up():
    # Its own name and namespace: the speech and overlay nodes of the module's graph may still be
    # running, and the probe's publisher must count this node's subscription only (a count of
    # theirs let the probe publish before this node had matched it: lost, 1 run in 3).
    ns = '/speech_probe'
    proc = subprocess.Popen([entry_point('speech'), '--ros-args', '-r',
                             '__node:=speech_without_espeak',
                             '-r', f'__ns:={ns}', '-p', 'executable:=no-such-espeak-ng'],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=dict(os.environ))
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('speech_probe', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        pub = node.create_publisher(String, ns + topics.GUIDANCE_COMMAND, RELIABLE)
        diags: list = []
        node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, diags.append, RELIABLE)

        def status():
            found = [
                s for d in diags for s in d.status if s.name.startswith('speech_without_espeak')
            ]
            return found[-1] if found else None
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (pub.get_subscription_count()
                                                   and status() is not None):
            executor.spin_once(timeout_sec=0.05)
        for text in ('Front 7', 'Left 3', 'Right max'):
            pub.publish(String(data=text))

        def taken(st) -> int:
            return int({kv.key: kv.value for kv in st.values}.get('frames_in',
                                                                  0)) if st is not None else 0
        deadline = time.monotonic() + 30        # until /diagnostics shows the three commands taken
        while time.monotonic() < deadline and taken(status()) < 3:
            executor.spin_once(timeout_sec=0.05)
        st = status()
        assert taken(st) == 3, st
        assert st is not None and proc.poll() is None
        assert (
            st.level == DiagnosticStatus.WARN
            and 'no-such-espeak-ng is not installed' in st.message)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
        proc.terminate()
        log = proc.communicate(timeout=15)[0]
    assert log.count('not installed') == 1, log


def test_free_space_scan_over_dds_follows_rep_117_in_each_case(tmp_path):
    """
    free_space's scan over DDS follows REP 117 in each case.

    free_space on a rig whose fisheye sees 120 deg (the floor beside the wearer leaves its view),
    in a namespace of its own: the module's graph (its free_space on the default rig) is still
    running.
    """
    data = rig_to_dict(RIG)
    data['fisheye']['fov_deg'] = 120.0
    rig_file = save_rig(rig_from_dict(data), tmp_path / 'rig.yaml')
    ns = '/narrow_view'
    inputs = {'plane': (TransformStamped, ns + topics.FLOOR_PLANE, RELIABLE),
              'obstacles': (PointCloud2, ns + topics.OBSTACLE_POINTS, RELIABLE),
              'mask': (Image, ns + topics.FLOOR_EXPANDED_MASK, RELIABLE)}
    feeder = NodeFeeder({'free_space': [*NODE_ARGS['free_space'], '-r', f'__ns:={ns}']},
                        rig_file=rig_file,
                        inputs=inputs, outputs={'scan': (LaserScan, ns + topics.FREE_SPACE_SCAN,
                                                         RELIABLE)})

    def capture(stamp: int, mask: np.ndarray) -> dict:
        depth, fisheye = make_header(stamp,
                                     topics.DEPTH_FRAME), make_header(stamp, topics.FISHEYE_FRAME)
        return {'plane': matrix_to_transform(T_DEPTH_FOOTPRINT, depth, topics.FOOTPRINT_FRAME),
                'obstacles': points_to_cloud(np.zeros((0, 3), np.float32), depth),
                'mask': array_to_image(mask, 'mono8', fisheye)}

    cases = {'walls': room_mask(), 'floor everywhere': np.full((MODEL.height, MODEL.width), 255,
                                                               np.uint8),
             'no floor': np.zeros((MODEL.height, MODEL.width), np.uint8)}
    try:
        feeder.warm_up(S, capture(S, cases['no floor']), answer='scan')
        scans = {}
        for i, (name, mask) in enumerate(cases.items(), start=2):
            assert feeder.round_trip(i * S, capture(i * S, mask), answer='scan'), name
            scans[name] = next(m for m in feeder.got['scan'] if stamp_to_ns(m.header.stamp) == i
                               * S)
    finally:
        feeder.close()
    for scan in scans.values():
        assert math.isclose(scan.range_min, 0.3, abs_tol=1e-6) and scan.range_max == 20.0
    ranges = {name: np.asarray(scan.ranges) for name, scan in scans.items()}
    intensities = {name: np.asarray(scan.intensities) for name, scan in scans.items()}
    # A ray that ends at an occupied cell (the base of the room's end wall): its distance,
    # intensity 1.
    assert ranges['walls'][90] == pytest.approx(6.0, abs=0.15) and intensities['walls'][90] == 1.0
    # Free to range_max: +inf. One that ends where the floor leaves the view (unknown): its
    # distance, intensity 0.
    assert np.isposinf(ranges['floor everywhere'][80:101]).all()
    side = ranges['floor everywhere'][:20]
    assert np.isfinite(side).all() and (0.3 <= side).all() and (side < 20).all()
    assert (intensities['floor everywhere'][:20] == 0).all()
    # No floor information at all: every range NaN.
    assert np.isnan(ranges['no floor']).all() and ranges['no floor'].size == 181
