# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Supervision of real graph nodes.

SIGKILL one, see it restarted and answering; the backoff; its children.

The nodes are the graph's own guidance and speech nodes, started as the launcher starts them
(graph_commands under a Supervisor), with a quick backoff and a short stable time so the test
can see the delay double and then reset. The test plays free_space (grids on /free_space/grid)
and watches /guidance/sectors; speech runs a stand-in for espeak-ng that sleeps (the node's
child, in its process group) and writes its pid, so that a crashed speech node's child can be
looked for.
"""
from __future__ import annotations

import os
from pathlib import Path
import re
import signal
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.supervisor import ChildSpec
from guidance_nodes.launcher.supervisor import Supervisor
from launcher_fixtures import descendants
from launcher_fixtures import process_gone
from msg_adapters import grid_to_occupancy
from msg_adapters import make_header
from msg_adapters import stamp_to_ns
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from sensor_msgs.msg import LaserScan

BACKOFF_INITIAL_S, BACKOFF_MAX_S, STABLE_S = 0.5, 8.0, 20.0
START_TIMEOUT_S = 90.0      # a node's imports take a few seconds on a loaded machine
S = 1_000_000_000
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
DEATH = re.compile(
    r'node (\w+) died \(exit code (-?\d+)\) after ([\d.]+) s; restart in ([\d.]+) s'
)


class FreeSpaceStandIn:
    """Publish grids as free_space does and collects the sectors guidance answers them with."""

    def __init__(self) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('supervision_test_free_space', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.grids = self.node.create_publisher(OccupancyGrid, topics.FREE_SPACE_GRID, LATCHED)
        self.answered: set[int] = set()
        self.node.create_subscription(LaserScan, topics.GUIDANCE_SECTORS,
                                      lambda m: self.answered.add(stamp_to_ns(m.header.stamp)),
                                      RELIABLE)
        self.next_stamp = 100 * S

    def spin_until(self, predicate, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while not predicate():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def answered_again(self, timeout_s: float = START_TIMEOUT_S) -> bool:
        """
        Publish grids until one is answered.

        Each is 3.1 s of capture time later, so guidance says its command again.
        """
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            stamp = self.next_stamp
            self.next_stamp += 3_100_000_000
            cells = np.zeros((40, 40), np.int8)             # 2 m x 2 m free ahead of the wearer
            self.grids.publish(grid_to_occupancy(cells, 0.05, (0.0, -1.0),
                                                 make_header(stamp, topics.FOOTPRINT_FRAME)))
            if self.spin_until(lambda: stamp in self.answered, 1.0):
                return True
        return False

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def _fake_espeak(folder: Path) -> tuple[Path, Path]:
    """Make an 'espeak-ng' that writes its pid and then sleeps (as if speaking a long sentence)."""
    pids = folder / 'espeak_pids.txt'
    script = folder / 'fake-espeak-ng'
    script.write_text(f'#!/bin/sh\necho $$ >> {pids}\nexec sleep 120\n')
    script.chmod(0o755)
    return script, pids


def _pids(path: Path) -> list[int]:
    return [int(line) for line in path.read_text().split()] if path.is_file() else []


@pytest.fixture
def supervised(tmp_path):
    script, pids = _fake_espeak(tmp_path)
    nodes = tuple(spec for spec in PROCESSING_NODES if spec.name in ('guidance', 'speech'))
    commands = graph_commands(nodes, rig_file=paths.default_rig_file(),
                              overrides=(f'speech.executable:={script}',))
    logs: list[str] = []
    sup = Supervisor([ChildSpec(name, argv) for name, argv in commands.items()],
                     env=dict(os.environ),
                     startup_s=START_TIMEOUT_S, backoff_initial_s=BACKOFF_INITIAL_S,
                     backoff_max_s=BACKOFF_MAX_S,
                     stable_s=STABLE_S, echo=False, log=logs.append)
    stand_in = FreeSpaceStandIn()
    sup.start()
    try:
        yield sup, stand_in, pids, logs
    finally:
        sup.stop()
        stand_in.close()


def _kill_and_see_it_back(sup: Supervisor, stand_in: FreeSpaceStandIn, name: str) -> float:
    """
    SIGKILL the node.

    Wait for its restart and (guidance) its answers; when it came back (monotonic s).
    """
    pid, restarts = sup.pids()[name], sup.restarts[name]
    os.kill(pid, signal.SIGKILL)
    assert stand_in.spin_until(lambda: sup.restarts[name] == restarts + 1
                               and sup.pids().get(name, pid) != pid,
                               BACKOFF_MAX_S + 5), f'{name} was not restarted'
    back_s = time.monotonic()
    if name == 'guidance':
        assert stand_in.answered_again(), (
            f'the restarted guidance node does not answer: restarts {sup.restarts[name]},'
            f' its output {sup.tail(name)}')
    return back_s


def test_a_killed_node_is_restarted_answering_and_the_backoff_resets_after_a_stable_run(
    supervised,
):
    sup, stand_in, _pids_file, logs = supervised
    assert stand_in.answered_again(), f'guidance never answered: {sup.tail("guidance")}'
    sup.mark_up(['guidance'])
    # a crash soon after start: delay 0.5 s
    _kill_and_see_it_back(sup, stand_in, 'guidance')
    back_s = _kill_and_see_it_back(sup, stand_in, 'guidance')  # again at once: doubled, 1 s
    # A stable run: still answering after STABLE_S, then the next crash starts the backoff afresh.
    while time.monotonic() - back_s < STABLE_S + 0.5:
        assert stand_in.answered_again(5.0), 'guidance stopped answering during its stable run'
    _kill_and_see_it_back(sup, stand_in, 'guidance')
    deaths = [DEATH.search(line) for line in logs if 'died' in line]
    assert all(deaths) and [d.group(1) for d in deaths] == ['guidance'] * 3, logs
    assert [int(d.group(2)) for d in deaths] == [-signal.SIGKILL] * 3
    ran_s = [float(d.group(3)) for d in deaths]
    assert ran_s[0] < STABLE_S and ran_s[1] < STABLE_S <= ran_s[2], ran_s
    assert [float(d.group(4)) for d in deaths] == [BACKOFF_INITIAL_S, 2 * BACKOFF_INITIAL_S,
                                                   BACKOFF_INITIAL_S]
    assert sup.failure is None and sup.restarts == {'guidance': 3, 'speech': 0}


def test_a_crashed_nodes_children_are_gone_and_the_new_node_works(supervised):
    sup, stand_in, pids_file, logs = supervised
    # guidance's commands make speech start its 'espeak-ng', which then sleeps.
    assert stand_in.spin_until(lambda: stand_in.answered_again(5.0) and _pids(pids_file),
                               START_TIMEOUT_S), \
        f'speech never started espeak-ng: {sup.tail("speech")}'
    sup.mark_up(['guidance', 'speech'])
    speech_pid, [child] = sup.pids()['speech'], _pids(pids_file)
    assert child in descendants(speech_pid) and not process_gone(child)
    _kill_and_see_it_back(sup, stand_in, 'speech')
    assert process_gone(child), 'the killed speech node left its espeak-ng running'
    # The new speech node speaks the next commands: a new espeak-ng, a child of the new node.
    assert stand_in.spin_until(
        lambda: stand_in.answered_again(5.0) and len(_pids(pids_file)) == 2, START_TIMEOUT_S
    ), f'the restarted speech node does not speak: {sup.tail("speech")}'
    assert _pids(pids_file)[1] in descendants(sup.pids()['speech'])
    assert any('node speech died (exit code -9)' in line for line in logs), logs
