# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Helpers of the ros_support tests: spinning with a deadline, the peer node as a subprocess."""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys
import time

from rclpy.executors import SingleThreadedExecutor

PEER = Path(__file__).with_name('runner_peer.py')


def spin_until(executor: SingleThreadedExecutor, predicate, timeout_s: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.05)
    return predicate()


def start_peer(*ros_args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(PEER), '--ros-args', *ros_args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))


def stop(proc: subprocess.Popen) -> None:
    """Terminate a peer that is still running; never leave one behind."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
