# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
floor_plane and floor_expansion as real processes over real DDS, fed from a bundled bag.

The test process replays the bag's depth and fisheye frames capture by capture (the next one
after the expanded mask of the last came back), scores the expanded masks against the bag's
/ground_truth/fisheye_floor_mask, checks the per-capture protocol, and that bad input is
answered (all-zero outputs, a reason on /diagnostics) while the nodes keep running.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.plane_message import transform_to_floor_plane
from guidance_nodes.scoring.floor import score_bag
from guidance_nodes.sim.bag_writer import TRUTH_FLOOR_PLANE
from msg_adapters import array_to_image
from msg_adapters import image_to_array
from msg_adapters import make_header
from msg_adapters import stamp_to_ns
from node_feeder import node_argv
from node_feeder import NodeProcesses
import numpy as np
import pytest
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image

BAG = paths.bags_dir() / 'indoor1_natural'
RELIABLE = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
NODES = ('floor_plane', 'floor_expansion')
TYPES = {'/depth/image_raw': Image, '/fisheye/image_raw': Image,
         '/fisheye/image_raw/compressed': CompressedImage}

needs_bag = pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(),
                               reason=f'bundled bag {BAG} is absent')


def read_captures(bag: Path) -> list[tuple[int, object, object]]:
    """
    Read every paired capture as rclpy messages.

    (stamp, depth Image, fisheye Image or CompressedImage) of each.
    """
    depth, fisheye = {}, {}
    for message in messages(bag, TYPES, deserialise=False):
        # the bag holds CDR, as DDS does
        msg = deserialize_message(message.data, TYPES[message.topic])
        (depth if message.topic == topics.DEPTH_IMAGE else fisheye)[message.stamp_ns] = msg
    return [(s, depth[s], fisheye[s]) for s in sorted(fisheye) if s in depth]


def _wait_args(name: str) -> list[str]:
    """
    Return the arguments that let the expansion wait for its plane.

    The expansion waits for its plane as long as a loaded machine may need (a lockstep replay never
    goes without it; at load 6 on 2 cores floor_plane took over the default 0.5 s).
    """
    return ['-p', 'input_wait_s:=10.0'] if name == 'floor_expansion' else []


class Graph(NodeProcesses):
    """The two nodes under test (subprocesses) and a test node that feeds and watches them."""

    def __init__(self, rig_file: Path) -> None:
        super().__init__({name: node_argv(name, '-p', f'rig_file:={rig_file}', *_wait_args(name))
                          for name in NODES},
                         test_node='floor_nodes_test_feeder')
        self.pubs = {'depth': self.node.create_publisher(Image, topics.DEPTH_IMAGE, RELIABLE),
                     'fisheye': self.node.create_publisher(CompressedImage,
                                                           topics.FISHEYE_COMPRESSED, RELIABLE),
                     'raw': self.node.create_publisher(Image, topics.FISHEYE_IMAGE, RELIABLE)}
        self.got: dict[str, list] = {k: [] for k in ('expanded', 'plane', 'depth_mask', 'diag')}
        sub = self.node.create_subscription
        sub(Image, topics.FLOOR_EXPANDED_MASK, self.got['expanded'].append, RELIABLE)
        sub(TransformStamped, topics.FLOOR_PLANE, self.got['plane'].append, RELIABLE)
        sub(Image, topics.FLOOR_DEPTH_MASK, self.got['depth_mask'].append, RELIABLE)
        sub(DiagnosticArray, topics.DIAGNOSTICS, self.got['diag'].append, RELIABLE)

    def send(self, depth, fisheye) -> None:
        self.pubs['depth'].publish(depth)
        self.pubs['raw' if isinstance(fisheye, Image) else 'fisheye'].publish(fisheye)

    def round_trip(self, stamp: int, depth, fisheye, timeout_s: float = 20.0) -> bool:
        self.send(depth, fisheye)
        return self.spin_until(lambda: stamp in self.stamps('expanded'), timeout_s)

    def depth_first_round_trip(self, stamp: int, depth, fisheye, timeout_s: float = 20.0) -> bool:
        """
        Send the depth frame, then the fisheye frame, each waiting for its new mask.

        The depth frame, a new depth mask of it back, then the fisheye frame and a new expanded
        mask: floor_expansion answers a frame whose depth outputs are not in within input_wait_s
        (0.5 s) without floor, and a loaded machine (load 12 in the full suite) can keep
        floor_plane longer than that.
        """
        masks, answers = self.stamps('depth_mask').count(stamp), self.stamps('expanded').count(
            stamp
        )
        self.pubs['depth'].publish(depth)
        if not self.spin_until(lambda: self.stamps('depth_mask').count(stamp) > masks, timeout_s):
            return False
        self.pubs['raw' if isinstance(fisheye, Image) else 'fisheye'].publish(fisheye)
        return self.spin_until(lambda: self.stamps('expanded').count(stamp) > answers, timeout_s)

    def close(self) -> str:
        """Stop the nodes; their output with their exit codes."""
        logs = super().close()
        return '\n'.join(f'--- {name} (exit {proc.returncode})\n{logs[name]}' for name,
                         proc in self.procs.items())


def _restamped(msg, stamp_ns: int):
    """Return a copy of the message under another stamp."""
    out = copy.deepcopy(msg)
    out.header.stamp = make_header(stamp_ns, msg.header.frame_id).stamp
    return out


def _diagnostic_messages(graph: Graph, node_name: str) -> list[str]:
    return [
        f'{s.message} {" ".join(kv.value for kv in s.values)}' for a in graph.got['diag']
        for s in a.status if s.hardware_id == node_name]


def _floor_plane_matched(graph: Graph) -> bool:
    """
    floor_plane's outputs matched their readers (its /diagnostics 'subscribers').

    The test's mask and plane readers and floor_expansion's four. Only then is the first capture
    sent: with stamp checks a repeated capture is refused as a duplicate, so a mask lost before the
    match is not sent again.
    """
    wanted = {topics.FLOOR_DEPTH_MASK: 2, topics.FLOOR_PLANE: 2, topics.OBSTACLE_POINTS: 1,
              topics.FLOOR_DROPS: 1}
    for array in reversed(graph.got['diag']):
        for status in array.status:
            if status.hardware_id == 'floor_plane':
                said = {kv.key: kv.value for kv in status.values}.get('subscribers', '')
                counts = dict(item.rsplit('=', 1) for item in said.split())
                return all(int(counts.get(topic, 0)) >= n for topic, n in wanted.items())
    return False


@needs_bag
def test_bag_replayed_through_both_nodes_meets_the_floor_targets():
    captures = read_captures(BAG)
    assert len(captures) >= 5
    graph = Graph(BAG / 'rig.yaml')
    try:
        ok = graph.spin_until(lambda: all(p.get_subscription_count() > 0
                                          for p in graph.pubs.values())
                              and graph.node.count_publishers(topics.FLOOR_EXPANDED_MASK) > 0,
                              60.0)
        assert ok, 'the nodes under test did not come up'
        assert graph.spin_until(lambda: _floor_plane_matched(graph),
                                60.0), "floor_plane's outputs are not matched"
        # A writer may see a reader before the reader sees it: send the first capture ahead, under
        # stamps of its own before the bag's, until it makes the whole round trip; then every
        # capture goes one at a time. A new stamp each time, 1 ms apart: a repeated one is refused
        # as a duplicate, so a depth frame floor_expansion's reader missed never came again (a
        # clean-clone CI run failed so).
        stamp0, depth0, fisheye0 = captures[0]
        warm_up: list[int] = []

        def answered_with_floor() -> bool:   # floor_plane's writer matched by floor_expansion too
            stamp = stamp0 - 1_000_000_000 + 1_000_000 * len(warm_up)
            warm_up.append(stamp)
            return (
                graph.depth_first_round_trip(stamp, _restamped(depth0, stamp),
                                             _restamped(fisheye0, stamp), 3.0)
                and image_to_array(
                    [m for m in graph.got['expanded'] if stamp_to_ns(m.header.stamp) == stamp][-1]
                ).any()
            )
        assert any(answered_with_floor() for _ in range(20)), 'no round trip with floor'
        for stamp, depth, fisheye in captures:
            assert graph.depth_first_round_trip(stamp, depth,
                                                fisheye), f'no expanded mask for capture {stamp}'

        expanded = {stamp_to_ns(m.header.stamp): image_to_array(m) for m in graph.got['expanded']}
        score = score_bag(BAG, expanded)
        assert not score.missing
        # test_regression's figures for this bag (the same two nodes, the same captures), less
        # 0.005.
        assert score.case.precision >= 0.9858 and score.case.recall >= 0.9711, score.case
        # Per-capture protocol: one depth mask and one plane per depth frame, stamped by it.
        later = [s for s, _d, _f in captures[1:]]
        assert all(graph.stamps('depth_mask').count(s) == 1 for s in later)
        assert all(graph.stamps('plane').count(s) == 1 for s in later)
        plane = graph.got['plane'][-1]
        assert (plane.header.frame_id, plane.child_frame_id) == (topics.DEPTH_FRAME,
                                                                 topics.FOOTPRINT_FRAME)
        # The planes that came over DDS are the simulator's true floor: height within 1 cm, tilt
        # 0.5 deg.
        truth = {m.stamp_ns: transform_to_floor_plane(m.msg)
                 for m in messages(BAG, (TRUTH_FLOOR_PLANE,))}
        for msg in (m for m in graph.got['plane'] if stamp_to_ns(m.header.stamp) not in warm_up):
            got, true = transform_to_floor_plane(msg), truth[stamp_to_ns(msg.header.stamp)]
            assert abs(got.offset - true.offset) < 0.01, (got.offset, true.offset)
            assert math.degrees(math.acos(min(1.0,
                                              float(got.normal @ true.normal)))) < 0.5, (got, true)
        mask_msg = graph.got['expanded'][-1]
        assert mask_msg.encoding == 'mono8' and mask_msg.header.frame_id == topics.FISHEYE_FRAME

        # Bad input: a colour image on the depth topic and a half-size raw fisheye frame.
        bad_stamp = captures[-1][0] + 1_000_000_000
        bad_depth = array_to_image(np.zeros((480, 640, 3), np.uint8), 'rgb8',
                                   make_header(bad_stamp, topics.DEPTH_FRAME))
        small = array_to_image(np.zeros((480, 640, 3), np.uint8), 'bgr8',
                               make_header(bad_stamp, topics.FISHEYE_FRAME))
        assert graph.round_trip(bad_stamp, bad_depth, small), 'bad input was not answered'
        answer = next(m for m in graph.got['expanded'] if stamp_to_ns(m.header.stamp) == bad_stamp)
        assert not image_to_array(answer).any() and bad_stamp not in graph.stamps('plane')
        assert graph.spin_until(lambda: any('bad /depth/image_raw' in m
                                            for m in _diagnostic_messages(graph, 'floor_plane'))
                                and any('bad /fisheye/image_raw' in m
                                        for m in _diagnostic_messages(graph, 'floor_expansion')),
                                10.0), 'no reason on /diagnostics'
        # No floor in view (all depth invalid): no plane, empty masks, and why on /diagnostics.
        blind_stamp = bad_stamp + 500_000_000
        blind = array_to_image(np.zeros((480, 640), np.uint16), '16UC1',
                               make_header(blind_stamp, topics.DEPTH_FRAME))
        assert graph.round_trip(blind_stamp, blind, _restamped(captures[1][2], blind_stamp))
        answer = next(m for m in graph.got['expanded']
                      if stamp_to_ns(m.header.stamp) == blind_stamp)
        assert not image_to_array(answer).any() and blind_stamp not in graph.stamps('plane')
        depth_mask = next(m for m in graph.got['depth_mask']
                          if stamp_to_ns(m.header.stamp) == blind_stamp)
        assert not image_to_array(depth_mask).any()
        assert graph.spin_until(lambda: any('no floor: too little valid depth' in m
                                            for m in _diagnostic_messages(graph, 'floor_plane')),
                                10.0)
        # ... and they keep running: a good capture still comes through.
        stamp, depth, fisheye = captures[1]
        again = blind_stamp + 1_000_000_000
        assert graph.round_trip(again, _restamped(depth, again), _restamped(fisheye, again))
        answer = next(m for m in graph.got['expanded'] if stamp_to_ns(m.header.stamp) == again)
        assert image_to_array(answer).any()
    finally:
        logs = graph.close()
    assert 'Traceback' not in logs, logs


# The config files hold only values that differ from the defaults: floor_expansion's is checked in
# test_expansion_options.py, floor_plane's (and the other nodes') in test_node_parameters.py.
