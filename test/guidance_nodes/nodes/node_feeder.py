# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only.

Graph nodes as processes with extra ROS arguments, fed a bundled bag's captures over DDS.

NodeProcesses (the processes, a test node of its own context, spin_until, close) is what the node
tests' feeders share; NodeFeeder adds publishers and subscriptions given as tables:

    feeder = NodeFeeder({'floor_plane': ['-r', '__ns:=/rig']}, rig_file=..., inputs={...},
                        outputs={...})
    feeder.warm_up(first_capture, answer='mask')   # repeat the first capture until it comes back
    feeder.round_trip(capture, answer='mask')       # one capture, wait for its answer

`inputs` and `outputs` map a key to (message class, topic, QoS); a capture is a dict of the same
keys as `inputs` with the messages to publish, and a stamp.
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from pathlib import Path
import subprocess
import sys
import time
from typing import Any, Iterable

from diagnostic_msgs.msg import DiagnosticArray
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import messages
from msg_adapters import array_to_image
from msg_adapters import colour_image_to_bgr
from msg_adapters import stamp_to_ns
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import CompressedImage
from sensor_msgs.msg import Image

BAG = paths.bags_dir() / 'indoor1_natural'
RELIABLE = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)


@dataclass(frozen=True)
class Capture:
    stamp_ns: int
    depth: Image
    fisheye: Any      # CompressedImage as in the bag, or a raw bgr8 Image (raw_fisheye=True)


def bag_captures(bag: Path = BAG, *, raw_fisheye: bool = False) -> list[Capture]:
    """Read the bag's paired captures as rclpy messages (the fisheye as bgr8 when raw_fisheye)."""
    kinds = {topics.DEPTH_IMAGE: Image, topics.FISHEYE_COMPRESSED: CompressedImage}
    depth, fisheye = {}, {}
    for m in messages(bag, kinds, deserialise=False):
        msg = deserialize_message(m.data, kinds[m.topic])
        (depth if m.topic == topics.DEPTH_IMAGE else fisheye)[m.stamp_ns] = msg
    out = []
    for stamp in sorted(set(depth) & set(fisheye)):
        image = fisheye[stamp]
        if raw_fisheye:
            image = array_to_image(colour_image_to_bgr(image), 'bgr8', image.header)
        out.append(Capture(stamp, depth[stamp], image))
    return out


def node_argv(name: str, *extra: str) -> list[str]:
    """Build a node entry point's command line with its config file and extra ROS arguments."""
    return [str(Path(sys.executable).parent / name), '--ros-args', '--params-file',
            str(paths.config_dir() / f'{name}.yaml'), *extra]


class NodeProcesses:
    """Nodes under test as subprocesses and a test node (a context of its own) talking to them."""

    def __init__(self, argvs: dict[str, list[str]], *, test_node: str) -> None:
        self.procs = {name: subprocess.Popen(argv, stdout=subprocess.PIPE,
                                             stderr=subprocess.STDOUT, text=True,
                                             env=dict(os.environ)) for name, argv in argvs.items()}
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(test_node, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.got: dict[str, list] = {}

    def spin_until(self, predicate, timeout_s: float) -> bool:
        """
        Spin the test node until predicate() holds or timeout_s passed.

        A node that exited fails.
        """
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            for name, proc in self.procs.items():
                assert proc.poll() is None, f'{name} exited: {proc.stdout.read()}'
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def stamps(self, key: str) -> list[int]:
        return [stamp_to_ns(m.header.stamp) for m in self.got[key]]

    def close(self) -> dict[str, str]:
        """Stop the nodes; their output by name."""
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        logs = {}
        for name, proc in self.procs.items():
            proc.terminate()
            try:
                logs[name] = proc.communicate(timeout=15)[0]
            except subprocess.TimeoutExpired:
                proc.kill()
                logs[name] = proc.communicate()[0]
        return logs


class NodeFeeder(NodeProcesses):
    """Publish the nodes' inputs and collects their outputs and /diagnostics."""

    def __init__(self, nodes: dict[str, list[str]], *, rig_file: Path, inputs: dict[str, tuple],
                 outputs: dict[str, tuple]) -> None:
        super().__init__({name: node_argv(name, '-p', f'rig_file:={rig_file}', *extra) for name,
                          extra in nodes.items()},
                         test_node='node_feeder')
        self.pubs = {key: self.node.create_publisher(cls, topic, qos) for key,
                     (cls, topic, qos) in inputs.items()}
        self.got = {key: [] for key in (*outputs, 'diag')}
        self.subs = {key: self.node.create_subscription(cls, topic, self.got[key].append, qos)
                     for key, (cls, topic, qos) in outputs.items()}
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self.got['diag'].append,
                                      RELIABLE)

    def wait_connected(self, timeout_s: float = 60.0) -> None:
        assert self.spin_until(lambda: all(p.get_subscription_count() > 0
                                           for p in self.pubs.values()), timeout_s), \
            f'the nodes under test did not come up: {self.logs_so_far()}'

    def send(self, capture: dict[str, Any]) -> None:
        for key, msg in capture.items():
            self.pubs[key].publish(msg)

    def round_trip(self, stamp_ns: int, capture: dict[str, Any], *, answer: str,
                   timeout_s: float = 20.0) -> bool:
        self.send(capture)
        return self.spin_until(lambda: stamp_ns in self.stamps(answer), timeout_s)

    def warm_up(self, stamp_ns: int, capture: dict[str, Any], *, answer: str,
                matched: Iterable[str] = ()) -> None:
        """
        Repeat a capture until one makes the round trip.

        A writer may see a reader before the reader sees it. The outputs named in `matched` are
        waited for too, until our reader matched their writer (an output the round trip does not
        wait for would lose what comes before that).
        """
        self.wait_connected()
        assert self.spin_until(lambda: all(self.subs[key].get_publisher_count() > 0
                                           for key in matched), 60.0), \
            {key: self.subs[key].get_publisher_count() for key in matched}
        assert any(self.round_trip(stamp_ns, capture, answer=answer, timeout_s=3.0)
                   for _ in range(20)), \
            f'no round trip: {self.last_diagnostics()}'

    def last_diagnostics(self) -> dict[str, dict[str, str]]:
        """Each status's last values (and its message under 'message'), by status name."""
        last: dict[str, dict[str, str]] = {}
        for array in self.got['diag']:
            for status in array.status:
                last[status.name] = {'message': status.message, **{kv.key: kv.value
                                                                   for kv in status.values}}
        return last

    def logs_so_far(self) -> str:
        return ', '.join(f'{name}: {"running" if p.poll() is None else p.returncode}' for name,
                         p in self.procs.items())
