# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Sensor inputs take best-effort publishers as well as reliable ones.

Best-effort publishers are third-party drivers' SensorDataQoS.

floor_plane and floor_expansion as real processes; the test node publishes a bundled bag's depth
frames and raw bgr8 fisheye frames with rclpy's qos_profile_sensor_data (best effort, as a camera
driver does), one capture after the other's answer, and then the same captures reliable: every
capture is answered, with the same masks, and /diagnostics says which publishers matched.
"""
from __future__ import annotations

import copy
import dataclasses

from guidance_nodes import topics
from msg_adapters import image_to_array
from msg_adapters import ns_to_stamp
from msg_adapters import stamp_to_ns
from node_feeder import BAG
from node_feeder import bag_captures
from node_feeder import Capture
from node_feeder import NodeFeeder
from node_feeder import RELIABLE
import numpy as np
import pytest
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Image

needs_bag = pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(),
                               reason=f'bundled bag {BAG} is absent')
OUTPUTS = {'depth_mask': (Image, topics.FLOOR_DEPTH_MASK, RELIABLE),
           'expanded': (Image, topics.FLOOR_EXPANDED_MASK, RELIABLE)}
CHECKED = (('floor_plane: floor plane', topics.DEPTH_IMAGE), ('floor_expansion: floor expansion',
                                                              topics.FISHEYE_IMAGE))
# A publisher of a process an earlier test killed stays in discovery until its lease runs out (20
# s; in a loaded full suite '1 reliable, 1 best-effort' was still said after 30 s): the reports are
# waited for until they name the feeder's publisher, others may be listed beside it.
LINGERING_LEASE_WAIT_S = 30.0
SAMPLING_APART_SHARE = 1e-4   # of a mask's pixels, between two runs of the same captures


def _masks(feeder: NodeFeeder, key: str, stamps: list[int]) -> dict[int, np.ndarray]:
    return {stamp_to_ns(m.header.stamp): image_to_array(m) for m in feeder.got[key]
            if stamp_to_ns(m.header.stamp) in stamps}


def _round_trip(feeder: NodeFeeder, capture, timeout_s: float = 20.0, floor: bool = False) -> bool:
    """
    Send a capture depth first and wait for its floor mask, then for its expanded mask.

    Depth first, a new floor mask of it back, then the fisheye frame and a new expanded mask (with
    floor, if asked) back: floor_expansion answers a frame whose depth outputs are not in within
    its input_wait_s (0.5 s) without floor, and under load floor_plane can take longer than that.
    """
    def answers(key: str) -> list:
        return [m for m in feeder.got[key] if stamp_to_ns(m.header.stamp) == capture.stamp_ns]
    masks_before, expanded_before = len(answers('depth_mask')), len(answers('expanded'))
    feeder.send({'depth': capture.depth})
    if not feeder.spin_until(lambda: len(answers('depth_mask')) > masks_before, timeout_s):
        return False
    feeder.send({'fisheye': capture.fisheye})
    return feeder.spin_until(lambda: any(not floor or image_to_array(m).any()
                                         for m in answers('expanded')[expanded_before:]),
                             timeout_s)


def _restamped(capture: Capture, stamp_ns: int) -> Capture:
    """Return a copy of the capture whose two messages carry stamp_ns."""
    if stamp_ns == capture.stamp_ns:
        return capture
    depth, fisheye = copy.deepcopy(capture.depth), copy.deepcopy(capture.fisheye)
    depth.header.stamp = fisheye.header.stamp = ns_to_stamp(stamp_ns)
    return dataclasses.replace(capture, stamp_ns=stamp_ns, depth=depth, fisheye=fisheye)


def _feed(qos, captures, alone) -> tuple[dict[str, dict[int, np.ndarray]], dict]:
    """
    Publish the captures with qos; return their masks and the last /diagnostics values.

    The masks answered to captures[1:] published with qos, and the last /diagnostics values once
    alone(text) holds for the checked inputs' reports (the feeder's publisher is among those
    matched).
    """
    inputs = {'depth': (Image, topics.DEPTH_IMAGE, qos), 'fisheye': (Image, topics.FISHEYE_IMAGE,
                                                                     qos)}
    feeder = NodeFeeder({'floor_plane': [], 'floor_expansion': []}, rig_file=BAG / 'rig.yaml',
                        inputs=inputs,
                        outputs=OUTPUTS)
    try:
        # Warm up until an answer holds floor (floor_plane's writer matched by floor_expansion
        # too).
        feeder.wait_connected()
        # Each try a new stamp (1 ms apart, before the next capture's): a node refuses a stamp it
        # has had as a duplicate, so a repeated first capture never made the round trip again.
        tries = (_restamped(captures[0], captures[0].stamp_ns + k * 1_000_000) for k in range(20))
        assert any(_round_trip(feeder, c, timeout_s=3.0, floor=True) for c in tries), \
            f'no answer with floor: {feeder.last_diagnostics()}'
        for c in captures[1:]:
            assert _round_trip(feeder,
                               c), f'capture {c.stamp_ns} unanswered: {feeder.last_diagnostics()}'
        stamps = [c.stamp_ns for c in captures[1:]]
        masks = {key: _masks(feeder, key, stamps) for key in OUTPUTS}

        def reported() -> bool:
            values = feeder.last_diagnostics()
            return all(alone(values.get(status, {}).get(f'input {topic}', '')) for status,
                       topic in CHECKED)
        assert feeder.spin_until(reported, LINGERING_LEASE_WAIT_S), \
            {status: feeder.last_diagnostics().get(status, {}).get(f'input {topic}') for status,
             topic in CHECKED}
        return masks, feeder.last_diagnostics()
    finally:
        feeder.close()


@needs_bag
def test_best_effort_depth_and_fisheye_publishers_are_answered_as_reliable_ones_are():
    captures = bag_captures(raw_fisheye=True)
    assert len(captures) >= 6
    # Each input says which publishers it matched: the best-effort feeder's, then the reliable
    # one's.
    best_effort, _diag = _feed(qos_profile_sensor_data, captures, lambda said: said.startswith(
        'best-effort subscription; publishers: ') and said.endswith(' 1 best-effort'))
    stamps = [c.stamp_ns for c in captures[1:]]
    for key in OUTPUTS:   # every capture answered once per output
        assert sorted(best_effort[key]) == stamps, key
    # floor in each
    assert sum(int(m.any()) for m in best_effort['expanded'].values()) == len(stamps)
    reliable, _diag = _feed(RELIABLE, captures, lambda said: said.startswith(
        # the best-effort one gone
        'best-effort subscription; publishers: ') and said.endswith(' reliable'))
    assert sum(int(m.any()) for m in reliable['expanded'].values()) == len(stamps)
    # The same answers, whichever QoS the frames came with, up to RANSAC's draws: floor_plane's
    # random generator advances with every frame, and the warm-up repeats the first capture until
    # one makes the round trip (more often under load), so the two runs sample differently (one run
    # in two under load: 1 of 307200 depth mask pixels apart).
    for key in OUTPUTS:
        for stamp in stamps:
            apart = np.count_nonzero(best_effort[key][stamp] != reliable[key][stamp])
            assert apart <= SAMPLING_APART_SHARE * best_effort[key][stamp].size, (
                key, stamp, apart,)
