# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`guidance-launch live` with the cameras replaced by a replay source (the drivers' replay_bag).

The driver processes are the real depth_bridge and fisheye_driver, supervised by the launcher;
only the hardware is a recorded walk (real frames). Checked: the live recording holds exactly
the frames the drivers published, each with its camera_info, synchronised stamps, and the rig,
and it replays like a bundled bag; an existing folder is never overwritten; with the whole
processing graph, /guidance/sectors answers the drivers' captures.
"""
from __future__ import annotations

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import threading
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from guidance_nodes.launcher.graph import DRIVER_NODES
from guidance_nodes.launcher.live import run_live
from guidance_nodes.launcher.record import RecordError
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'drivers'))
from driver_fixtures import (  # noqa: E402, I100  (a sibling helper, after its sys.path line)
    Probe,
    real_frames,
    write_input_bag,
)

pytestmark = pytest.mark.skipif(real_frames() is None,
                                reason=f"real frames missing in {paths.real_data('cape_tunnel')}")
FPS = 5.0
CAPTURES = 5


@pytest.fixture(scope='module')
def walk(tmp_path_factory):
    """Write a bag of 5 synchronised captures at 5 Hz (a 1 s loop) of real depth and fisheye."""
    path = tmp_path_factory.mktemp('walk') / 'walk'
    captures = write_input_bag(path, captures=CAPTURES, fps=FPS)
    period_ns = captures[-1][0] - captures[0][0] + int(1e9 / FPS)
    return path, {stamp % period_ns: (depth, fisheye) for stamp, depth,
                  fisheye in captures}, period_ns


def _replay_params(bag: Path) -> tuple[str, ...]:
    return (f'depth_bridge.replay_bag:={bag}', f'fisheye_driver.replay_bag:={bag}')


def _read_bag(path: Path) -> dict[str, list]:
    out: dict[str, list] = {}
    for message in messages(path):
        out.setdefault(message.topic, []).append(message.msg)
    return out


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def test_live_records_what_the_drivers_publish_and_it_replays(tmp_path, walk):
    from guidance_nodes.launcher.bag_source import BagSource
    from msg_adapters import image_to_array
    bag, frames, period_ns = walk
    out = tmp_path / 'recorded'
    stop, result = threading.Event(), {}
    probe = Probe(tmp_path, image_topic=topics.FISHEYE_IMAGE, info_topic=topics.FISHEYE_INFO,
                  node='fisheye_driver', expect_images=10, timeout_s=60, linger_s=2.0)

    def live():
        try:
            result['counts'] = run_live(rig_file=bag / 'rig.yaml', record=out,
                                        overrides=_replay_params(bag),
                                        stop=stop, nodes=DRIVER_NODES, echo_nodes=False,
                                        say=lambda _t: None)
        except Exception as err:   # noqa: BLE001 - reported by the assertion below
            result['error'] = err
    runner = threading.Thread(target=live)
    runner.start()
    try:
        probe.result(timeout_s=90)   # the drivers streamed 8 fisheye frames to a subscriber
    finally:
        probe.kill()
        stop.set()
        runner.join(30)
    assert 'error' not in result, result.get('error')
    assert (
        result['counts'][topics.FISHEYE_IMAGE] >= 6 and result['counts'][topics.DEPTH_IMAGE] >= 6
    ), result['counts']

    assert (out / 'rig.yaml').read_bytes() == (bag / 'rig.yaml').read_bytes()
    recorded = _read_bag(out)
    for topic, camera in ((topics.DEPTH_IMAGE, 0), (topics.FISHEYE_IMAGE, 1)):
        for msg in recorded[topic]:      # every recorded frame is the bag frame due at its stamp
            np.testing.assert_array_equal(image_to_array(msg),
                                          frames[_stamp(msg) % period_ns][camera])
    depth_stamps = {_stamp(m) for m in recorded[topics.DEPTH_IMAGE]}
    fisheye_stamps = {_stamp(m) for m in recorded[topics.FISHEYE_IMAGE]}
    # synced
    assert len(depth_stamps & fisheye_stamps) >= min(len(depth_stamps), len(fisheye_stamps)) - 2
    for image_topic, info_topic in ((topics.DEPTH_IMAGE, topics.DEPTH_INFO),
                                    (topics.FISHEYE_IMAGE, topics.FISHEYE_INFO)):
        # an info for every image between the
        info_stamps = {_stamp(m) for m in recorded[info_topic]}
        # first and last (start/stop are mid-stream)
        images = {_stamp(m) for m in recorded[image_topic]}
        assert {s for s in images if min(info_stamps) <= s <= max(info_stamps)} <= info_stamps

    source = BagSource(out)        # what `guidance-launch replay` reads
    assert source.rig_file == out / 'rig.yaml' and source.fisheye_topic == topics.FISHEYE_IMAGE
    captures = [c for c in source.captures() if c.has_fisheye]
    assert len(captures) >= 5

    def has_depth(capture):
        return any(m.topic == topics.DEPTH_IMAGE and m.stamp_ns == capture.stamp_ns
                   for m in capture.messages)
    # The two drivers start independently: the first captures may lack depth, the last one may be
    # cut by the stop; every capture in between holds its depth frame, infos first, fisheye last.
    first = next(i for i, c in enumerate(captures) if has_depth(c))
    for capture in captures[first:-1]:
        assert has_depth(capture), [(c.stamp_ns,
                                     [(m.topic,
                                       m.stamp_ns) for m in c.messages]) for c in captures]
        assert [m.topic for m in capture.messages][-1] == topics.FISHEYE_IMAGE


def test_live_never_overwrites_a_recording(tmp_path, walk):
    bag, _frames, _period = walk
    existing = tmp_path / 'walk1'
    existing.mkdir()
    (existing / 'keep.txt').write_text('a user recording')
    with pytest.raises(RecordError, match='exists already'):
        run_live(rig_file=bag / 'rig.yaml', record=existing, overrides=_replay_params(bag),
                 stop=threading.Event(), nodes=DRIVER_NODES, echo_nodes=False, say=lambda _t: None)
    result = subprocess.run([str(Path(sys.executable).with_name('guidance-launch')), 'live',
                             '--record', str(existing)],
                            capture_output=True, text=True, timeout=60, env=dict(os.environ))
    assert result.returncode == 1 and 'exists already' in result.stderr
    assert [p.name for p in existing.iterdir()] == ['keep.txt']


def test_the_whole_live_graph_answers_the_drivers(tmp_path, walk):
    """
    `guidance-launch live` as a user starts it.

    Sectors answer the drivers; the recording replays.
    """
    import rclpy
    from sensor_msgs.msg import LaserScan
    bag, frames, period_ns = walk
    argv = [str(Path(sys.executable).with_name('guidance-launch')), 'live', '--rig',
            str(bag / 'rig.yaml'),
            '--record', str(tmp_path / 'recorded')]
    for param in _replay_params(bag):
        argv += ['--param', param]
    launcher = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                env=dict(os.environ), start_new_session=True)
    sectors: list[int] = []
    rclpy.init()
    try:
        node = rclpy.create_node('live_test_listener')
        node.create_subscription(LaserScan, topics.GUIDANCE_SECTORS,
                                 lambda m: sectors.append(_stamp(m)), 10)
        deadline = time.monotonic() + 90
        # Run on past the first answers: the recorder joins the graph a moment after the drivers
        # start, so the recording holds fewer captures than were answered.
        while len(sectors) < 20 and time.monotonic() < deadline and launcher.poll() is None:
            rclpy.spin_once(node, timeout_sec=0.1)
        node.destroy_node()
    finally:
        rclpy.shutdown()
        if launcher.poll() is None:
            os.killpg(launcher.pid, signal.SIGINT)
        output, _ = launcher.communicate(timeout=30)
    assert len(sectors) >= 3, output[-3000:]
    assert all(stamp % period_ns in frames for stamp in sectors)   # stamped by a driver capture
    assert launcher.returncode == 0, output[-3000:]
    assert f'messages to {tmp_path / "recorded"}' in output
    # The live recording replays like a bundled bag, in lockstep: every full capture is answered.
    recorded = tmp_path / 'recorded'
    replay = subprocess.run([argv[0], 'replay', str(recorded), '--lockstep', '--max-frames', '3',
                             '--timeout', '10'], capture_output=True, text=True, timeout=180,
                            env=dict(os.environ))
    assert replay.returncode == 0, replay.stderr[-3000:]
    assert 'recorded: 3 captures in, ' in replay.stderr, replay.stderr[-3000:]
    assert set(_dropped_stamps_ms(replay.stderr)) <= _fisheye_only_captures_ms(
        recorded, 3
    ), replay.stderr[-3000:]


def _dropped_stamps_ms(summary: str) -> list[int]:
    match = re.search(r'DROPPED \d+ captures .*stamps \[s\]: ([0-9., ]+)', summary)
    return [round(float(s) * 1000) for s in match.group(1).split(',')] if match else []


def _fisheye_only_captures_ms(bag: Path, count: int) -> set[int]:
    """
    Return the captures of a live recording without a depth frame.

    The first, when the fisheye driver started streaming before the depth bridge (see the report:
    the graph leaves them unanswered).
    """
    from guidance_nodes.launcher.bag_source import BagSource
    captures = list(BagSource(bag).captures(max_captures=count))
    return {round(c.stamp_ns / 1e6) for c in captures
            if c.has_fisheye and not any(m.topic == topics.DEPTH_IMAGE for m in c.messages)}
