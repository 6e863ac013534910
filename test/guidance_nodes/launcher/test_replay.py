# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Replay.

Tiny real bags through a test-only graph node over DDS; lockstep, rate, errors, recording.
"""
from __future__ import annotations

from pathlib import Path
import subprocess
import threading
import time

from guidance_nodes.bag_reading import messages
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.player import Player
from guidance_nodes.launcher.replay import ReplayJob
from guidance_nodes.launcher.replay import ReplayOptions
from guidance_nodes.launcher.replay import run_replay
from guidance_nodes.launcher.supervisor import StartupFailure
from launcher_fixtures import child_env
from launcher_fixtures import FRAME_PERIOD_NS
from launcher_fixtures import launcher_cmd
from launcher_fixtures import TS
from launcher_fixtures import write_tiny_bag
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rosbags.rosbag2 import StoragePlugin

FAKE = (NodeSpec('fake_graph', 'fake_graph_node'),)


def _options(**kw) -> ReplayOptions:
    base = {'nodes': FAKE, 'env': child_env(), 'progress': False, 'answer_timeout_s': 2.0,
            'say': lambda _t: None, 'ready_timeout_s': 60.0}
    return ReplayOptions(**{**base, **kw})


def _sectors_stamps(bag: Path) -> list[int]:
    return [m.stamp_ns for m in messages(bag, ('/guidance/sectors',), deserialise=False)]


def test_captures_group_depth_within_tolerance_before_their_fisheye_frame(tmp_path):
    # depth 20 ms late
    stamps = write_tiny_bag(tmp_path / 'bag', frames=3, depth_offset_ns=20_000_000)
    captures = list(BagSource(tmp_path / 'bag').captures(pair_tolerance_s=0.04))
    assert [c.stamp_ns for c in captures] == stamps and all(c.has_fisheye for c in captures)
    for capture in captures:
        assert [m.topic for m in capture.messages] == ['/depth/camera_info', '/depth/image_raw',
                                                       '/fisheye/image_raw/compressed']
        assert capture.messages[1].stamp_ns == capture.stamp_ns + 20_000_000
    late = list(BagSource(tmp_path / 'bag').captures(pair_tolerance_s=0.01))
    # its depth goes next
    assert [m.topic for m in late[0].messages] == ['/fisheye/image_raw/compressed']
    assert [m.topic for m in late[-1].messages] == ['/depth/camera_info', '/depth/image_raw']
    assert not late[-1].has_fisheye


@pytest.mark.parametrize('storage, compression', [(StoragePlugin.SQLITE3, 'message'),
                                                  (StoragePlugin.SQLITE3, 'file'),
                                                  (StoragePlugin.MCAP, 'message'),
                                                  (StoragePlugin.MCAP, 'none')],
                         ids=['sqlite-zstd-message', 'sqlite-zstd-file', 'mcap-zstd-message',
                              'mcap'])
def test_compressed_and_mcap_bags_read_the_same_as_a_plain_one(tmp_path, storage, compression):
    write_tiny_bag(tmp_path / 'plain', frames=3)
    write_tiny_bag(tmp_path / 'other', frames=3, storage=storage, compression=compression)
    plain, other = BagSource(tmp_path / 'plain'), BagSource(tmp_path / 'other')
    assert other.fisheye_topic == '/fisheye/image_raw/compressed' and other.fisheye_count == 3
    assert other.rig_file == tmp_path / 'other' / 'rig.yaml'
    assert [[(m.topic, m.stamp_ns, m.data) for m in c.messages] for c in other.captures()] == \
        [[(m.topic, m.stamp_ns, m.data) for m in c.messages] for c in plain.captures()]


def test_a_bag_broken_midway_replays_its_readable_part_and_says_so(tmp_path):
    stamps = write_tiny_bag(tmp_path / 'bag', frames=3, storage=StoragePlugin.MCAP)
    [mcap] = list((tmp_path / 'bag').glob('*.mcap'))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) * 4 // 5])   # cut in the second chunk
    source = BagSource(tmp_path / 'bag')
    captures = [c.stamp_ns for c in source.captures() if c.has_fisheye]
    assert captures == stamps[:len(captures)] and len(captures) < 3
    assert 'cannot open the bag' in source.damage and 'record by record' in source.damage


def test_lockstep_replay_answers_every_capture_and_records_stamped_outputs(tmp_path):
    stamps = write_tiny_bag(tmp_path / 'bag', frames=8)
    [stats] = run_replay([ReplayJob(tmp_path / 'bag', tmp_path / 'out')], _options(lockstep=True))
    assert (stats.captures_in, stats.answered, stats.dropped) == (8, 8, 0)
    assert len(stats.latencies_s) == 8 and stats.captures_per_s > 0
    assert _sectors_stamps(tmp_path / 'out') == stamps
    assert stats.recorded['/guidance/sectors'] == 8 and stats.recorded['/guidance/command'] == 8
    assert (tmp_path / 'out' / 'rig.yaml').read_bytes() == (
        tmp_path / 'bag' / 'rig.yaml'
    ).read_bytes()


def test_lockstep_counts_unanswered_captures_as_dropped(tmp_path):
    stamps = write_tiny_bag(tmp_path / 'bag', frames=6)
    [stats] = run_replay([ReplayJob(tmp_path / 'bag')],
                         _options(lockstep=True, answer_timeout_s=0.5,
                                  overrides=('fake_graph.drop_every:=3',)))
    assert (stats.captures_in, stats.answered, stats.dropped) == (6, 4, 2)
    assert stats.dropped_stamps_ns == [stamps[2], stamps[5]]


def test_rate_replay_of_an_mcap_bag_with_raw_fisheye_keeps_the_recorded_timing(tmp_path):
    frames, rate = 10, 0.5
    write_tiny_bag(tmp_path / 'bag', frames=frames, compressed=False, storage=StoragePlugin.MCAP)
    [stats] = run_replay([ReplayJob(tmp_path / 'bag')], _options(rate=rate))
    assert (stats.captures_in, stats.answered, stats.dropped) == (frames, frames, 0)
    recorded_s = (frames - 1) * FRAME_PERIOD_NS / 1e9
    assert stats.wall_s >= 0.95 * recorded_s / rate


def test_a_node_that_dies_midway_is_restarted_and_the_replay_goes_on(tmp_path):
    stamps = write_tiny_bag(tmp_path / 'bag', frames=12)
    [stats] = run_replay([ReplayJob(tmp_path / 'bag')],
                         _options(lockstep=True, answer_timeout_s=3.0,
                                  overrides=('fake_graph.die_after:=4',
                                             f'fake_graph.die_once_file:={tmp_path / "died"}')))
    assert stats.restarts['fake_graph'] == 1
    # at most the capture it died on is lost (it is published once more after 2 s, and answered
    # when the restarted node is back by then): the replay waits for the node before going on
    assert stats.captures_in == 12 and stats.answered + stats.dropped == 12
    assert stats.dropped_stamps_ns in ([], [stamps[3]]) and stats.resent >= 1


def test_a_node_that_cannot_start_stops_the_replay_with_its_reason(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    with pytest.raises(StartupFailure, match='fake graph cannot start') as info:
        run_replay([ReplayJob(tmp_path / 'bag')],
                   _options(lockstep=True, overrides=('fake_graph.fail_at_start:=true',)))
    assert info.value.name == 'fake_graph' and info.value.exit_code == 1


def test_the_player_publishes_the_bag_bytes_unchanged(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=3)
    source = BagSource(tmp_path / 'bag')
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('bytes_check', context=context)
        got: list[bytes] = []
        from rclpy.qos import QoSProfile
        from rclpy.qos import ReliabilityPolicy
        from sensor_msgs.msg import Image
        node.create_subscription(Image, '/depth/image_raw', got.append,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
                                 raw=True)
        player = Player(node, input_types={t: source.topics[t] for t in source.input_topics})
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        threading.Thread(target=executor.spin, daemon=True).start()
        deadline = time.monotonic() + 5
        while (player.publishers['/depth/image_raw'].get_subscription_count() < 1
               and time.monotonic() < deadline):
            time.sleep(0.02)
        player.play(source, lockstep=False, rate=4.0, answer_timeout_s=0.1, stop=threading.Event(),
                    check=lambda: None, progress=False)
        deadline = time.monotonic() + 5
        while len(got) < 3 and time.monotonic() < deadline:
            time.sleep(0.02)
        executor.shutdown(timeout_sec=2.0)
    finally:
        rclpy.shutdown(context=context)
    sent = [m.data for c in source.captures() for m in c.messages if m.topic == '/depth/image_raw']
    assert got == sent


# -- the command line: errors come before anything starts, clearly and without a traceback ------
def _run_cli(*args: str, timeout_s: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run(launcher_cmd(*args), env=child_env(), capture_output=True, text=True,
                          timeout=timeout_s)


def test_record_refuses_an_existing_folder_before_starting_anything(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    (tmp_path / 'out').mkdir()
    (tmp_path / 'out' / 'notes.txt').write_text('mine')
    result = _run_cli('replay', str(tmp_path / 'bag'), '--lockstep', '--record',
                      str(tmp_path / 'out'))
    assert result.returncode == 1
    assert 'exists already' in result.stderr and 'Traceback' not in result.stderr
    assert 'starting' not in result.stderr                  # refused before any node started
    assert [p.name for p in (tmp_path / 'out').iterdir()] == ['notes.txt']


def test_a_corrupt_bag_is_a_clear_error(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    [db] = list((tmp_path / 'bag').glob('*.db3'))
    db.write_bytes(b'this is not an sqlite database' * 100)
    result = _run_cli('replay', str(tmp_path / 'bag'), '--lockstep')
    assert result.returncode == 1
    assert 'cannot' in result.stderr and str(tmp_path / 'bag') in result.stderr
    assert 'Traceback' not in result.stderr
    (tmp_path / 'bag' / 'metadata.yaml').write_text('rosbag2_bagfile_information: [not: {a bag')
    result = _run_cli('replay', str(tmp_path / 'bag'))
    assert (
        result.returncode == 1 and 'cannot open the bag' in result.stderr
        and 'Traceback' not in result.stderr)


def test_a_bag_without_input_topics_or_no_bag_at_all_is_a_clear_error(tmp_path):
    from rosbags.rosbag2 import Writer
    writer = Writer(tmp_path / 'other', version=9)
    writer.open()
    writer.add_connection('/chatter', 'std_msgs/msg/String', typestore=TS)
    writer.close()
    result = _run_cli('replay', str(tmp_path / 'other'), '--lockstep')
    assert (
        result.returncode == 1 and 'no /depth/image_raw' in result.stderr
        and '/chatter' in result.stderr)
    result = _run_cli('replay', str(tmp_path / 'missing'))
    assert (
        result.returncode == 1 and 'no such bag' in result.stderr
        and 'Traceback' not in result.stderr)


def test_a_malformed_override_is_a_clear_error(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    result = _run_cli('replay', str(tmp_path / 'bag'), '--param', 'nosuchnode.x:=1')
    assert result.returncode == 1 and "no node 'nosuchnode'" in result.stderr
    result = _run_cli('replay', str(tmp_path / 'bag'), '--param', 'guidance.x=1')
    assert result.returncode == 1 and 'NODE.NAME:=VALUE' in result.stderr


def test_bags_share_a_graph_in_time_order_and_overlapping_ones_get_their_own(tmp_path):
    from types import SimpleNamespace

    from guidance_nodes.launcher.replay import plan_graphs
    rig_a, rig_b = tmp_path / 'a.yaml', tmp_path / 'b.yaml'
    rig_a.write_text('a')
    rig_b.write_text('b')
    span = lambda start, end: SimpleNamespace(start_ns=start, end_ns=end)   # noqa: E731
    sources = [span(50, 60), span(10, 20), span(15, 30), span(30, 40), span(0, 5)]
    plan = plan_graphs([rig_a, rig_a, rig_a, rig_a, rig_b], sources)
    assert plan == [(rig_a, [1, 3, 0]), (rig_a, [2]), (rig_b, [4])]


def test_lockstep_waits_for_inputs_until_shortly_before_a_resend_and_the_user_overrides_win():
    from guidance_nodes.launcher.graph import graph_commands
    from guidance_nodes.launcher.graph import PROCESSING_NODES
    from guidance_nodes.launcher.progress import RESEND_AFTER_S
    from guidance_nodes.launcher.replay import LOCKSTEP_INPUT_WAIT_S
    from guidance_nodes.launcher.replay import lockstep_overrides

    # longer than live, answered before a resend
    assert 0.5 < LOCKSTEP_INPUT_WAIT_S < RESEND_AFTER_S
    waits = lockstep_overrides(PROCESSING_NODES)
    assert waits == (f'floor_expansion.input_wait_s:={LOCKSTEP_INPUT_WAIT_S}',
                     f'free_space.input_wait_s:={LOCKSTEP_INPUT_WAIT_S}')
    without_free_space = tuple(spec for spec in PROCESSING_NODES if spec.name != 'free_space')
    assert lockstep_overrides(without_free_space) == waits[:1]
    argv = graph_commands(PROCESSING_NODES, rig_file=Path('rig.yaml'),
                          overrides=waits
                          + ('floor_expansion.input_wait_s:=0.2',))['floor_expansion']
    assigned = [argv[i + 1] for i, a in enumerate(argv) if a == '-p'
                and argv[i + 1].startswith('input_wait_s')]
    # ROS takes the last
    assert assigned == [f'input_wait_s:={LOCKSTEP_INPUT_WAIT_S}', 'input_wait_s:=0.2']
