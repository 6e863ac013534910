# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-launch with the real nodes.

Live (drivers replaying a bag), replay, signals, start failures.
"""
from __future__ import annotations

import importlib.util
import signal
import subprocess
import time

from guidance_nodes.bag_reading import bag_info
from guidance_nodes.launcher.graph import ALL_NODES
from launcher_fixtures import child_env
from launcher_fixtures import descendants
from launcher_fixtures import launcher_cmd
from launcher_fixtures import process_gone
from launcher_fixtures import write_tiny_bag


def test_every_node_of_the_graph_has_its_module():
    """A node module the graph names but that does not exist is a failure, not a reason to skip."""
    missing = [spec.name for spec in ALL_NODES if importlib.util.find_spec(spec.module) is None]
    assert not missing, f'node modules missing: {", ".join(missing)}'


def _start(*args: str) -> subprocess.Popen:
    return subprocess.Popen(launcher_cmd(*args), env=child_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE,
                            text=True)


def _wait_for_line(stream, needle: str, timeout_s: float) -> list[str]:
    """Lines read until one contains needle (the launcher writes to this pipe line by line)."""
    lines, deadline = [], time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = stream.readline()
        if not line:
            break
        lines.append(line)
        if needle in line:
            return lines
    raise AssertionError(f'no {needle!r} within {timeout_s} s:\n' + ''.join(lines[-30:]))


def _wait_for_frames(*alternatives: tuple[str, ...], count: int, timeout_s: float,
                     after_reader: str = '') -> None:
    """
    Wait until each group of topics has carried `count` images (any topic of the group).

    With after_reader, images count only once a node of that name reads every group: a loaded
    machine had the drivers' first frames seen here before the recorder had subscribed (a
    recording without depth).
    """
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy
    from sensor_msgs.msg import CompressedImage
    from sensor_msgs.msg import Image
    seen = [0] * len(alternatives)
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('cli_test_frames', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        for i, group in enumerate(alternatives):
            for topic in group:
                kind = CompressedImage if topic.endswith('/compressed') else Image
                node.create_subscription(kind, topic, lambda _m,
                                         i=i: seen.__setitem__(i, seen[i] + 1), qos,
                                         raw=True)
        deadline = time.monotonic() + timeout_s

        def read_by_reader() -> bool:
            readers = {topic: {info.node_name
                               for info in node.get_subscriptions_info_by_topic(topic)}
                       for group in alternatives for topic in group}
            return all(any(after_reader in readers[topic] for topic in group)
                       for group in alternatives)
        while after_reader and not read_by_reader() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        seen[:] = [0] * len(alternatives)
        while min(seen) < count and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    assert min(seen) >= count, f'images seen per camera within {timeout_s} s: {seen}'


def _stop_and_check(proc: subprocess.Popen, sig: int) -> tuple[int, float, str]:
    """
    Send sig; (exit code, seconds until every node was gone, the rest of stderr).

    The launcher promises the nodes' end within 5 s (SIGINT, SIGTERM, then SIGKILL); closing a
    recording after that is its own business, so the time is taken when the last node is gone.
    """
    family = descendants(proc.pid)
    assert len(family) >= 7, family
    started = time.monotonic()
    proc.send_signal(sig)
    deadline = started + 15.0   # init may take a moment to reap a reparented grandchild
    while not all(process_gone(p) for p in family) and time.monotonic() < deadline:
        time.sleep(0.02)
    nodes_gone_s = time.monotonic() - started
    try:
        _out, err = proc.communicate(timeout=15)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert [p for p in family if not process_gone(p)] == []
    return proc.returncode, nodes_gone_s, err


def test_ctrl_c_during_a_replay_stops_every_node_within_5_s(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=20)
    proc = _start('replay', str(tmp_path / 'bag'), '--rate', '0.05', '--param',
                  'speech.enabled:=false')
    # the first capture went out: the graph is up
    _wait_for_line(proc.stderr, 'captures', timeout_s=90)
    code, took_s, err = _stop_and_check(proc, signal.SIGINT)
    assert took_s < 5.0, err
    assert code == 130 and 'interrupted' in err


def test_live_runs_the_drivers_records_the_inputs_and_stops_on_sigterm(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=6)
    bag = tmp_path / 'bag'
    proc = _start('live', '--record', str(tmp_path / 'inputs'), '--param',
                  f'depth_bridge.replay_bag:={bag}',
                  '--param', f'fisheye_driver.replay_bag:={bag}', '--param',
                  'speech.enabled:=false')
    _wait_for_line(proc.stderr, 'Ctrl-C stops', timeout_s=60)
    _wait_for_frames(('/depth/image_raw',), ('/fisheye/image_raw',
                                             '/fisheye/image_raw/compressed'), count=5,
                     # the drivers started and replay their bag (the recorder listens too)
                     timeout_s=60)
    code, took_s, err = _stop_and_check(proc, signal.SIGTERM)
    assert code == 0 and took_s < 5.0, err
    assert (tmp_path / 'inputs' / 'rig.yaml').is_file()
    counts = bag_info(tmp_path / 'inputs').counts
    assert counts['/depth/image_raw'] > 0, counts
    assert counts['/fisheye/image_raw'] + counts['/fisheye/image_raw/compressed'] > 0, counts


def test_live_exits_non_zero_naming_the_driver_that_cannot_start(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    result = subprocess.run(launcher_cmd('live', '--param',
                                         f'depth_bridge.replay_bag:={tmp_path / "bag"}',
                                         '--param',
                                         'fisheye_driver.device:=/dev/no_such_video_device'),
                            env=child_env(), capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    last = result.stderr.strip().splitlines()[-1]
    assert 'fisheye_driver could not start' in last and '/dev/no_such_video_device' in last


def test_replay_exits_non_zero_when_a_node_cannot_start(tmp_path):
    write_tiny_bag(tmp_path / 'bag', frames=2)
    result = subprocess.run(launcher_cmd('replay', str(tmp_path / 'bag'), '--lockstep',
                                         '--param', 'floor_plane.rig_file:=/no/such/rig.yaml'),
                            env=child_env(), capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    last = result.stderr.strip().splitlines()[-1]
    assert 'floor_plane could not start' in last and '/no/such/rig.yaml' in last


def test_nodes_do_not_outlive_a_killed_launcher(tmp_path):
    """Even SIGKILL, which the launcher cannot handle, leaves no node behind (they get SIGTERM)."""
    write_tiny_bag(tmp_path / 'bag', frames=20)
    proc = _start('replay', str(tmp_path / 'bag'), '--rate', '0.05', '--param',
                  'speech.enabled:=false')
    _wait_for_line(proc.stderr, 'captures', timeout_s=90)
    family = descendants(proc.pid)
    assert len(family) >= 7
    proc.kill()
    proc.wait(timeout=10)
    deadline = time.monotonic() + 8.0     # the nodes' own SIGTERM handling: a clean rclpy shutdown
    while not all(process_gone(p) for p in family) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert [p for p in family if not process_gone(p)] == []
