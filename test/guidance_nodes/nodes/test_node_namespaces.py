# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Nodes take a namespace and remappings, and stamp with the rig file's frame ids.

The critical path (floor_plane, floor_expansion, free_space, guidance) as real processes, each
started with `-r __ns:=/rig`, floor_plane also with its depth input remapped to another driver's
name (`-r depth/image_raw:=/camera/depth/image_rect_raw`), on a rig file whose frame ids are not
the defaults. A bundled bag's captures go in; the outputs must come out under /rig/..., stamped
with the rig's frames, and nothing on the root names; the ROS graph must show every topic of these
nodes under /rig/ except the remapped input and the global ones (/tf, /tf_static, /diagnostics,
/rosout, /parameter_events).
"""
from __future__ import annotations

from geometry_msgs.msg import TransformStamped
from guidance_nodes import topics
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import rig_from_dict
from guidance_nodes.rig import rig_to_dict
from guidance_nodes.rig import save_rig
from node_feeder import BAG
from node_feeder import bag_captures
from node_feeder import NodeFeeder
from node_feeder import RELIABLE
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

needs_bag = pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(),
                               reason=f'bundled bag {BAG} is absent')
NAMESPACE = '/rig'
DEPTH_REMAPPED = '/camera/depth/image_rect_raw'
DEPTH_FRAME, FISHEYE_FRAME = 'rig_depth_optical', 'rig_fisheye_optical'
NODES = ('floor_plane', 'floor_expansion', 'free_space', 'guidance')
GLOBAL_TOPICS = {topics.TF, topics.TF_STATIC, topics.DIAGNOSTICS, '/rosout', '/parameter_events'}
OUTPUTS = {'depth_mask': (Image, topics.FLOOR_DEPTH_MASK), 'plane': (TransformStamped,
                                                                     topics.FLOOR_PLANE),
           'expanded': (Image, topics.FLOOR_EXPANDED_MASK), 'scan': (LaserScan,
                                                                     topics.FREE_SPACE_SCAN),
           'sectors': (LaserScan, topics.GUIDANCE_SECTORS)}
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _in(namespace: str, topic: str) -> str:
    return namespace + topic


@pytest.fixture(scope='module')
def feeder(tmp_path_factory):
    data = rig_to_dict(load_rig(BAG / 'rig.yaml'))
    data['depth']['frame_id'], data['fisheye']['frame_id'] = DEPTH_FRAME, FISHEYE_FRAME
    rig_file = save_rig(rig_from_dict(data), tmp_path_factory.mktemp('rig') / 'rig.yaml')
    nodes = {name: ['-r', f'__ns:={NAMESPACE}'] for name in NODES}
    nodes['floor_plane'] += ['-r', f'{topics.relative(topics.DEPTH_IMAGE)}:={DEPTH_REMAPPED}']
    outputs = {'tf_static': (TFMessage, topics.TF_STATIC, LATCHED)}
    # under the namespace, and the root name (to stay silent)
    for key, (cls, topic) in OUTPUTS.items():
        outputs[f'{key}{NAMESPACE}'] = (cls, _in(NAMESPACE, topic), RELIABLE)
        outputs[key] = (cls, topic, RELIABLE)
    inputs = {'depth': (Image, DEPTH_REMAPPED, RELIABLE),
              'fisheye': (CompressedImage, _in(NAMESPACE, topics.FISHEYE_COMPRESSED), RELIABLE)}
    f = NodeFeeder(nodes, rig_file=rig_file, inputs=inputs, outputs=outputs)
    try:
        captures = bag_captures()[:4]
        first = captures[0]
        f.warm_up(first.stamp_ns, {'depth': first.depth, 'fisheye': first.fisheye},
                  answer=f'sectors{NAMESPACE}',
                  matched=[f'{key}{NAMESPACE}' for key in OUTPUTS])
        for c in captures[1:]:
            assert f.round_trip(c.stamp_ns, {'depth': c.depth, 'fisheye': c.fisheye},
                                answer=f'sectors{NAMESPACE}'), \
                f'capture {c.stamp_ns} unanswered: {f.last_diagnostics()}'
        f.stamps_sent = [c.stamp_ns for c in captures[1:]]
        yield f
    finally:
        f.close()


@needs_bag
def test_outputs_come_under_the_namespace_and_not_on_the_root_names(feeder):
    for key in OUTPUTS:
        assert set(feeder.stamps_sent) <= set(feeder.stamps(f'{key}{NAMESPACE}')), key
        assert feeder.got[key] == [], f'{key} published on the root name too'


@needs_bag
def test_outputs_carry_the_rig_files_frame_ids(feeder):
    assert {m.header.frame_id for m in feeder.got[f'depth_mask{NAMESPACE}']} == {DEPTH_FRAME}
    assert {(m.header.frame_id, m.child_frame_id) for m in feeder.got[f'plane{NAMESPACE}']} == \
        {(DEPTH_FRAME, topics.FOOTPRINT_FRAME)}
    assert {m.header.frame_id for m in feeder.got[f'expanded{NAMESPACE}']} == {FISHEYE_FRAME}
    for key in ('scan', 'sectors'):
        assert {m.header.frame_id
                for m in feeder.got[f'{key}{NAMESPACE}']} == {topics.FOOTPRINT_FRAME}
    # /tf stays global (tf2's convention)
    assert feeder.spin_until(lambda: feeder.got['tf_static'], 10.0)
    static = feeder.got['tf_static'][-1].transforms[0]
    assert (static.header.frame_id, static.child_frame_id) == (DEPTH_FRAME, FISHEYE_FRAME)


@needs_bag
def test_the_graph_shows_every_topic_of_the_nodes_under_the_namespace(feeder):
    seen = {}
    for name in NODES:
        pubs = feeder.node.get_publisher_names_and_types_by_node(name, NAMESPACE)
        subs = feeder.node.get_subscriber_names_and_types_by_node(name, NAMESPACE)
        seen[name] = {topic for topic, _types in (*pubs, *subs)}
        strays = {t for t in seen[name] - GLOBAL_TOPICS - {DEPTH_REMAPPED}
                  if not t.startswith(NAMESPACE + '/')}
        assert not strays, f'{name}: {strays}'
    assert (
        DEPTH_REMAPPED in seen['floor_plane']
        and _in(NAMESPACE, topics.DEPTH_IMAGE) not in seen['floor_plane'])
    assert _in(NAMESPACE, topics.FISHEYE_COMPRESSED) in seen['floor_expansion']
    assert _in(NAMESPACE, topics.FREE_SPACE_GRID) in seen['free_space'] & seen['guidance']
