"""Sensor inputs take best-effort publishers (third-party drivers' SensorDataQoS) as well as reliable ones.

floor_plane and floor_expansion as real processes; the test node publishes a bundled bag's depth
frames and raw bgr8 fisheye frames with rclpy's qos_profile_sensor_data (best effort, as a
camera driver does), one capture after the other's answer, and then the same captures reliable:
every capture is answered, with the same masks, and /diagnostics says which publishers matched.
"""
from __future__ import annotations

import numpy as np
import pytest
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Image

from guidance_nodes import topics
from msg_adapters import image_to_array, stamp_to_ns
from node_feeder import BAG, RELIABLE, NodeFeeder, bag_captures

needs_bag = pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(), reason=f'bundled bag {BAG} is absent')
OUTPUTS = {'depth_mask': (Image, topics.FLOOR_DEPTH_MASK, RELIABLE),
           'expanded': (Image, topics.FLOOR_EXPANDED_MASK, RELIABLE)}


def _masks(feeder: NodeFeeder, key: str, stamps: list[int]) -> dict[int, np.ndarray]:
    return {stamp_to_ns(m.header.stamp): image_to_array(m) for m in feeder.got[key]
            if stamp_to_ns(m.header.stamp) in stamps}


def _feed(qos, captures) -> tuple[dict[str, dict[int, np.ndarray]], dict]:
    """The masks answered to captures[1:] published with qos, and the last /diagnostics values."""
    inputs = {'depth': (Image, topics.DEPTH_IMAGE, qos), 'fisheye': (Image, topics.FISHEYE_IMAGE, qos)}
    feeder = NodeFeeder({'floor_plane': [], 'floor_expansion': []}, rig_file=BAG / 'rig.yaml', inputs=inputs,
                        outputs=OUTPUTS)
    try:
        first = captures[0]
        feeder.warm_up(first.stamp_ns, {'depth': first.depth, 'fisheye': first.fisheye}, answer='expanded')
        for c in captures[1:]:
            assert feeder.round_trip(c.stamp_ns, {'depth': c.depth, 'fisheye': c.fisheye}, answer='expanded'), \
                f'capture {c.stamp_ns} unanswered: {feeder.last_diagnostics()}'
        stamps = [c.stamp_ns for c in captures[1:]]
        masks = {key: _masks(feeder, key, stamps) for key in OUTPUTS}

        def reported() -> bool:
            values = feeder.last_diagnostics()
            return all('publishers: 1' in values.get(status, {}).get(f'input {topic}', '')
                       for status, topic in (('floor_plane: floor plane', topics.DEPTH_IMAGE),
                                             ('floor_expansion: floor expansion', topics.FISHEYE_IMAGE)))
        assert feeder.spin_until(reported, 15.0), feeder.last_diagnostics()
        return masks, feeder.last_diagnostics()
    finally:
        feeder.close()


@needs_bag
def test_best_effort_depth_and_fisheye_publishers_are_answered_as_reliable_ones_are():
    captures = bag_captures(raw_fisheye=True)
    assert len(captures) >= 6
    best_effort, diag = _feed(qos_profile_sensor_data, captures)
    stamps = [c.stamp_ns for c in captures[1:]]
    for key in OUTPUTS:   # every capture answered once per output
        assert sorted(best_effort[key]) == stamps, key
    # 'publishers: 1 best-effort' (and a reliable one too while the discovery of an earlier test's
    # process that was killed, not stopped, has not expired yet: its lease runs 20 s).
    for status, topic in (('floor_plane: floor plane', topics.DEPTH_IMAGE),
                          ('floor_expansion: floor expansion', topics.FISHEYE_IMAGE)):
        said = diag[status][f'input {topic}']
        assert said.startswith('best-effort subscription; publishers: ') and '1 best-effort' in said, said
    assert sum(int(m.any()) for m in best_effort['expanded'].values()) == len(stamps)   # floor in each
    reliable, diag = _feed(RELIABLE, captures)
    assert '1 reliable' in diag['floor_plane: floor plane'][f'input {topics.DEPTH_IMAGE}']
    for key in OUTPUTS:   # the same answers, whichever QoS the frames came with
        for stamp in stamps:
            np.testing.assert_array_equal(best_effort[key][stamp], reliable[key][stamp], err_msg=f'{key} {stamp}')
