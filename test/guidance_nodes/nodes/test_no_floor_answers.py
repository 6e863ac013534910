# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Without floor evidence the critical path says "no floor" the same way in scan, sectors and command.

floor_plane, floor_expansion, free_space and guidance as real processes, fed a bundled bag's
captures; between good ones, captures whose depth frame has no floor (no return at all as 16UC1
zeros, as 32FC1 NaN). Each such capture must give a scan of NaN, sectors of exactly 0 and the
command 'Stop, Front 1, no floor seen', never a free direction; the next good capture is answered
as before.
"""
from __future__ import annotations

import copy

from guidance_nodes import topics
from guidance_nodes.voice_command import NO_FLOOR_COMMAND
from msg_adapters import array_to_image
from msg_adapters import scan_to_ranges
from msg_adapters import stamp_to_ns
from node_feeder import BAG
from node_feeder import bag_captures
from node_feeder import NodeFeeder
from node_feeder import RELIABLE
import numpy as np
import pytest
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

needs_bag = pytest.mark.skipif(not (BAG / 'metadata.yaml').is_file(),
                               reason=f'bundled bag {BAG} is absent')
S = 1_000_000_000


def _no_floor_depth(depth: Image, encoding: str, stamp_ns: int) -> Image:
    """Make the depth frame with no return anywhere: zeros (16UC1) or NaN (32FC1), restamped."""
    shape = (depth.height, depth.width)
    empty = np.zeros(shape,
                     np.uint16) if encoding == '16UC1' else np.full(shape, np.nan, np.float32)
    header = copy.deepcopy(depth.header)
    header.stamp.sec, header.stamp.nanosec = divmod(stamp_ns, S)
    return array_to_image(empty, encoding, header)


def _restamped(msg, stamp_ns: int):
    out = copy.deepcopy(msg)
    out.header.stamp.sec, out.header.stamp.nanosec = divmod(stamp_ns, S)
    return out


@needs_bag
def test_no_floor_in_depth_gives_nan_scan_zero_sectors_and_says_no_floor_seen():
    inputs = {'depth': (Image, topics.DEPTH_IMAGE, RELIABLE),
              'fisheye': (CompressedImage, topics.FISHEYE_COMPRESSED, RELIABLE)}
    outputs = {'scan': (LaserScan, topics.FREE_SPACE_SCAN, RELIABLE),
               'sectors': (LaserScan, topics.GUIDANCE_SECTORS, RELIABLE)}
    feeder = NodeFeeder({name: [] for name in ('floor_plane', 'floor_expansion', 'free_space',
                                               'guidance')},
                        rig_file=BAG / 'rig.yaml', inputs=inputs, outputs=outputs)
    commands: list[str] = []
    feeder.node.create_subscription(String, topics.GUIDANCE_COMMAND,
                                    lambda m: commands.append(m.data), RELIABLE)
    good = bag_captures()
    # Good and floorless captures alternate, so that every capture changes the command (it is
    # published on a change): each one's command is the one that comes after its sectors.
    base = good[-1].stamp_ns + S
    plan = []   # (stamp, depth, fisheye, has floor)
    for i, encoding in enumerate(('16UC1', '32FC1', '16UC1')):
        stamp = base + 2 * i * S
        plan.append((stamp, _no_floor_depth(good[0].depth, encoding, stamp),
                     _restamped(good[0].fisheye, stamp), False))
        after, stamp = good[1 + i], stamp + S
        plan.append((stamp, _restamped(after.depth, stamp), _restamped(after.fisheye, stamp),
                     True))
    said = {}
    try:
        first = good[0]
        feeder.warm_up(first.stamp_ns, {'depth': first.depth, 'fisheye': first.fisheye},
                       answer='sectors',
                       matched=('scan',))
        assert feeder.spin_until(lambda: commands, 5.0), 'no command for the first capture'
        for stamp, depth, fisheye, _floor in plan:
            before = len(commands)
            assert feeder.round_trip(stamp, {'depth': depth, 'fisheye': fisheye},
                                     answer='sectors'), \
                f'capture {stamp} unanswered: {feeder.last_diagnostics()}'
            assert feeder.spin_until(lambda: len(commands) > before,
                                     5.0), f'no command for {stamp}: {commands}'
            said[stamp] = commands[-1]
    finally:
        feeder.close()
    scans = {stamp_to_ns(m.header.stamp): scan_to_ranges(m) for m in feeder.got['scan']}
    sectors = {stamp_to_ns(m.header.stamp): scan_to_ranges(m) for m in feeder.got['sectors']}
    for stamp, _depth, _fisheye, has_floor in plan:
        if has_floor:
            assert sectors[stamp].max() > 1.0 and np.isfinite(scans[stamp]).any(), stamp
            assert said[stamp] != NO_FLOOR_COMMAND and not said[stamp].startswith('Stop'), said
        else:
            assert np.isnan(scans[stamp]).all(), stamp
            assert list(sectors[stamp]) == [0.0] * 5, stamp
            assert said[stamp] == NO_FLOOR_COMMAND, said
