# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The supervisor.

Restart with backoff, stop within 5 s with no orphans, a child that cannot start.
"""
from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time

from guidance_nodes.launcher.supervisor import ChildSpec
from guidance_nodes.launcher.supervisor import StartupFailure
from guidance_nodes.launcher.supervisor import Supervisor
from launcher_fixtures import child_env
from launcher_fixtures import descendants
from launcher_fixtures import process_gone
import pytest

PY = sys.executable


def test_a_child_that_dies_is_restarted_with_growing_delays_and_logged():
    logs: list[str] = []
    dier = ChildSpec(
        'dier',
        [
            PY,
            '-c',
            (
                'import sys, time\nprint("up", flush=True)\ntime.sleep(0.2)\n'
                'print("lost the camera", file=sys.stderr, flush=True)\nsys.exit(3)'),
        ],
    )
    sup = Supervisor([dier], startup_s=0.05, backoff_initial_s=0.2, backoff_max_s=0.8, echo=False,
                     log=logs.append)
    sup.start()
    try:
        deadline = time.monotonic() + 15
        while sup.restarts['dier'] < 4 and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        sup.stop()
    assert sup.failure is None
    assert sup.restarts['dier'] >= 4
    deaths = [line for line in logs if 'died' in line]
    assert all('exit code 3' in line and 'lost the camera' in line for line in deaths)
    delays = [float(re.search(r'restart in ([\d.]+) s', line).group(1)) for line in deaths]
    assert delays[:4] == [0.2, 0.4, 0.8, 0.8]   # doubling, bounded by backoff_max_s
    assert sum('restarting node dier' in line for line in logs) == sup.restarts['dier']


def test_a_child_that_cannot_start_is_a_failure_with_its_reason():
    bad = ChildSpec(
        'depth_bridge',
        [
            PY,
            '-c',
            (
                'import sys\nprint("starting", flush=True)\n'
                'print("RigError: /nope/rig.yaml: no such file", file=sys.stderr)\nsys.exit(1)'),
        ],
    )
    good = ChildSpec('sleeper', [PY, '-c', 'import time; time.sleep(60)'])
    sup = Supervisor([good, bad], startup_s=3.0, echo=False, log=lambda _line: None)
    sup.start()
    try:
        with pytest.raises(StartupFailure) as info:
            sup.wait_started()
        sleeper = sup.pids()['sleeper']
    finally:
        sup.stop()
    assert info.value.name == 'depth_bridge' and info.value.exit_code == 1
    assert info.value.reason == 'RigError: /nope/rig.yaml: no such file'
    assert 'depth_bridge' in str(info.value) and 'no such file' in str(info.value)
    assert sup.restarts['depth_bridge'] == 0
    assert process_gone(sleeper)


def test_a_missing_executable_is_a_start_failure():
    sup = Supervisor([ChildSpec('ghost', ['/nonexistent/ghost-node'])], echo=False,
                     log=lambda _line: None)
    sup.start()
    try:
        with pytest.raises(StartupFailure, match='cannot execute'):
            sup.wait_started(timeout_s=2.0)
    finally:
        sup.stop()


READY_THEN_DIE = (
    'import sys, time\nfrom guidance_nodes.launcher.readiness import'
    ' notify_ready\nnotify_ready()\ntime.sleep(0.3)\nprint("cv2.error: !ssize.empty()",'
    ' file=sys.stderr, flush=True)\nsys.exit(1)')


def test_a_node_that_started_and_died_in_its_first_seconds_is_restarted_not_a_start_failure():
    """
    Issue 16.

    A bad frame 2 s after start used to be taken for 'cannot start' and ended the graph.
    """
    logs: list[str] = []
    early = ChildSpec('overlay_like', [PY, '-c', READY_THEN_DIE])
    critical = ChildSpec('floor_like', [PY, '-c', READY_THEN_DIE])
    sup = Supervisor([early, critical], env=child_env(), startup_s=30.0, backoff_initial_s=0.1,
                     backoff_max_s=0.2,
                     echo=False, log=logs.append)
    sup.start()
    try:
        deadline = time.monotonic() + 20
        while min(sup.restarts.values()) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        sup.stop()
    assert sup.failure is None, logs
    assert min(sup.restarts.values()) >= 2, logs
    assert any('node floor_like died (exit code 1)' in line and '!ssize.empty()' in line
               for line in logs)


def test_a_side_branch_that_cannot_start_is_left_out_and_the_graph_goes_on():
    logs: list[str] = []
    side = ChildSpec('overlay',
                     [PY, '-c',
                      'import sys\nprint("cannot start: bad parameter", file=sys.stderr)\n'
                      'sys.exit(1)'], critical=False)
    core = ChildSpec('floor_plane', [PY, '-c', 'import time; time.sleep(60)'])
    sup = Supervisor([side, core], startup_s=10.0, echo=False, log=logs.append)
    sup.start()
    try:
        deadline = time.monotonic() + 10
        while 'overlay' not in sup.unavailable and time.monotonic() < deadline:
            time.sleep(0.05)
        sup.check()                               # no StartupFailure: the critical path runs on
        assert 'floor_plane' in sup.pids()
    finally:
        sup.stop()
    assert sup.failure is None and sup.unavailable == {'overlay': 'cannot start: bad parameter'}
    assert any('node overlay could not start' in line and 'goes on without it' in line
               for line in logs)
    assert sup.restarts == {'overlay': 0, 'floor_plane': 0}


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_every_child_within_5_s_with_no_orphans(sig):
    harness = subprocess.Popen([PY, '-m', 'supervisor_harness'], env=child_env(),
                               stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        pids = json.loads(harness.stdout.readline())
        assert set(pids) == {'sleeper', 'stubborn', 'forker'}
        everyone = descendants(harness.pid)
        # the forker's grandchild too
        assert set(pids.values()) <= set(everyone) and len(everyone) >= 4
        started = time.monotonic()
        harness.send_signal(sig)
        code = harness.wait(timeout=10)
        took_s = time.monotonic() - started
    finally:
        if harness.poll() is None:
            harness.kill()
    assert code == 0, harness.stderr.read()
    assert took_s < 5.0
    deadline = time.monotonic() + 1.0   # init may take a moment to reap the reparented grandchild
    while not all(process_gone(pid) for pid in everyone) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [pid for pid in everyone if not process_gone(pid)] == []
    assert 'stubborn did not end on SIGINT or SIGTERM: killed' in harness.stderr.read()
