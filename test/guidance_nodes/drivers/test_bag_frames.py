# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""BagFrameSource: a recorded walk replayed as a camera, on a shared host-clock schedule."""
from __future__ import annotations

import threading

from driver_fixtures import real_frames
from driver_fixtures import write_input_bag
from guidance_nodes import paths
from guidance_nodes.drivers.bag_frames import BagFrameSource
from guidance_nodes.drivers.source import SourceUnavailable
import numpy as np
import pytest

pytestmark = pytest.mark.skipif(real_frames() is None,
                                reason=f"real frames missing in {paths.real_data('cape_tunnel')}")
FPS = 20.0


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('bags') / 'walk'
    return path, write_input_bag(path, captures=6, fps=FPS)


def _read(source: BagFrameSource, count: int, out: list) -> None:
    source.open()
    try:
        out.extend(source.read() for _ in range(count))
    finally:
        source.close()


def test_both_cameras_replay_the_bag_exactly_with_shared_stamps(bag):
    path, captures = bag
    depth, fisheye = BagFrameSource(path, camera='depth'), BagFrameSource(path, camera='fisheye')
    got_depth, got_fisheye = [], []
    threads = [threading.Thread(target=_read, args=(depth, 9, got_depth)),
               threading.Thread(target=_read, args=(fisheye, 9, got_fisheye))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    first_ns = captures[0][0]
    period_ns = captures[-1][0] - first_ns + int(1e9 / FPS)
    # 6 frames at 20 Hz loop every 0.3 s
    assert depth.period_ns == fisheye.period_ns == period_ns
    by_offset = {stamp - first_ns: (d, f) for stamp, d, f in captures}
    for got, index in ((got_depth, 0), (got_fisheye, 1)):
        assert len(got) == 9                                   # more than one loop
        for stamp_ns, frame in got:
            offset = stamp_ns % period_ns     # loops start at multiples of the period
            # bit-exact, right frame
            np.testing.assert_array_equal(frame, by_offset[offset][index])
        stamps = [s for s, _ in got]
        assert stamps == sorted(stamps) and len(set(stamps)) == 9
    assert got_depth[0][1].dtype == np.uint16 and got_fisheye[0][1].shape == (960, 1280, 3)
    # Run in parallel, the two cameras emit the same captures with the same stamps (a synced rig).
    # Under load one thread may start a few frames late: within the span both ran, every stamp of
    # one camera is a stamp of the other (a load of 12 once left 5 of 9 in common).
    depth_stamps, fisheye_stamps = {s for s, _ in got_depth}, {s for s, _ in got_fisheye}
    start, end = max(min(depth_stamps), min(fisheye_stamps)), min(max(depth_stamps),
                                                                  max(fisheye_stamps))
    both = [{s for s in stamps if start <= s <= end} for stamps in (depth_stamps, fisheye_stamps)]
    assert both[0] == both[1] and len(both[0]) >= 3, (sorted(depth_stamps), sorted(fisheye_stamps))


def test_missing_bag_and_missing_topic_are_named(tmp_path, bag):
    with pytest.raises(SourceUnavailable, match='no bag .* to replay'):
        BagFrameSource(tmp_path / 'nothing', camera='depth').open()
    path, _ = bag
    from rosbags.rosbag2 import Writer
    empty = tmp_path / 'no_fisheye'
    with Writer(empty, version=9) as writer:
        from msg_adapters import ROSBAGS
        writer.add_connection('/depth/image_raw', 'sensor_msgs/msg/Image',
                              typestore=ROSBAGS.typestore)
    with pytest.raises(SourceUnavailable,
                       match='has no /fisheye/image_raw or /fisheye/image_raw/compressed frames'):
        BagFrameSource(empty, camera='fisheye').open()
