# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""run_node in a real process: params file, SIGTERM / SIGINT shut down cleanly, start-up errors."""
from __future__ import annotations

import json
import signal
import time

import pytest
from ros_support_helpers import spin_until
from ros_support_helpers import start_peer
from ros_support_helpers import stop
import yaml


def read_params(proc, timeout_s: float = 20.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if line.startswith('PARAMS '):
            return json.loads(line[len('PARAMS '):])
        if not line and proc.poll() is not None:
            break
    raise AssertionError(
        f'the peer printed no parameters (exit {proc.poll()}): {proc.stderr.read()}'
    )


def test_params_file_and_sigterm(tmp_path):
    params = tmp_path / 'runner_peer.yaml'
    params.write_text(yaml.safe_dump({'runner_peer': {'ros__parameters': {
        'label': 'from the yaml file', 'thresholds': [2, 3], 'max_count': 11, 'period_s': 1}}}))
    proc = start_peer('--params-file', str(params), '-p', 'frame_id:=cli_frame')
    try:
        got = read_params(proc)
        assert got['label'] == 'from the yaml file' and got['max_count'] == 11
        assert got['thresholds'] == [2.0, 3.0] and got['period_s'] == 1.0
        assert got['frame_id'] == 'cli_frame' and got['latency_s'] == 0.012   # default kept
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=10) == 0
        err = proc.stderr.read()
        assert 'SIGTERM received, shutting down' in err and 'Traceback' not in err
    finally:
        stop(proc)


def test_sigint_is_clean():
    proc = start_peer()
    try:
        read_params(proc)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=10) == 0
        err = proc.stderr.read()
        assert (
            'SIGINT received' in err and 'Traceback' not in err and 'KeyboardInterrupt' not in err
        )
    finally:
        stop(proc)


@pytest.mark.parametrize('ros_args, message', [
    (('-p', 'fail_at_start:=true'),
     'cannot start: the rig file /nonexistent/rig.yaml cannot be read'),
    (('-p', 'period_s:=fast'), "cannot start: parameter period_s must be a number, got 'fast'"),
])
def test_startup_error_is_one_line_and_exit_1(ros_args, message):
    proc = start_peer(*ros_args)
    try:
        rc = proc.wait(timeout=20)
        err = proc.stderr.read()
        lines = [line for line in err.splitlines() if line.strip()]
        assert rc == 1
        assert len(lines) == 1 and message in lines[0] and '[ERROR]' in lines[0], err
    finally:
        stop(proc)


def test_malformed_params_file_is_one_line(tmp_path):
    params = tmp_path / 'bad.yaml'
    # mixed types: rcl refuses
    params.write_text('runner_peer:\n  ros__parameters:\n    thresholds: [1, 2.5]\n')
    proc = start_peer('--params-file', str(params))
    try:
        assert proc.wait(timeout=20) == 1
        err = proc.stderr.read()
        assert 'cannot start' in err and 'Traceback' not in err, err
    finally:
        stop(proc)


def test_error_escaping_a_callback_does_not_end_the_node(context):
    from diagnostic_msgs.msg import DiagnosticArray
    from guidance_nodes.ros_support.qos import DIAGNOSTICS_QOS
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    listener = Node('runner_listener', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(listener)
    frames_in: list[int] = []
    listener.create_subscription(DiagnosticArray, '/diagnostics', lambda m: frames_in.extend(
        int(kv.value) for st in m.status if st.name == 'runner_peer: peer' for kv in st.values
        if kv.key == 'frames_in'), DIAGNOSTICS_QOS)
    proc = start_peer('-p', 'raise_in_callback:=true')
    try:
        read_params(proc)
        # The first frame's callback raised; the node goes on taking frames after it.
        assert spin_until(executor, lambda: max(frames_in, default=0) >= 5,
                          timeout_s=30), frames_in
        assert proc.poll() is None, proc.stderr.read()      # still running
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=10) == 0
        err = proc.stderr.read()
        assert 'MessageError: image 5x4 bgr8: data has 59 bytes' in err and 'Traceback' not in err
    finally:
        stop(proc)
        executor.shutdown()
        listener.destroy_node()


def test_nodes_spin_on_the_events_executor_unless_told_otherwise(monkeypatch):
    from guidance_nodes.ros_support.runner import make_executor
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    rclpy.init()
    try:
        monkeypatch.delenv('GUIDANCE_EXECUTOR', raising=False)
        executor = make_executor()
        assert type(executor).__name__ == 'EventsExecutor'     # Jazzy's rclpy >= 7.1.4 has it
        executor.shutdown()
        monkeypatch.setenv('GUIDANCE_EXECUTOR', 'single')
        assert isinstance(make_executor(), SingleThreadedExecutor)
    finally:
        rclpy.shutdown()
