# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A running processing graph and a publisher of our own.

For hostile-input tests and the flood benchmark.

    # the graph's nodes under a Supervisor, as `live` runs them
    with GraphProbe(rig_file) as probe:
        probe.wait_ready()
        probe.publish(topics.DEPTH_IMAGE, depth_msg)  # rclpy messages or CDR bytes
        sectors = probe.sectors(stamp_ns, timeout_s=5)  # that capture's /guidance/sectors, or None
        probe.scans[stamp_ns]                         # /free_space/scan's ranges of that capture
        probe.rejections()                  # {(node, topic, code): count} from /diagnostics
        probe.peak_rss_mb()                           # {node: VmHWM of its process}

Like `guidance-launch live` with the drivers skipped and a publisher of our own (issue 16): the
nodes run on wall-clock time, each its own process, supervised (restarted when killed). One rclpy
node of ours publishes the inputs (reliable, as a bag player) and listens to the sectors, the
scan, the commands, /diagnostics and, when asked (`masks=True`), the expanded masks.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
import threading
import time
from typing import Any

from guidance_nodes import topics
from guidance_nodes.launcher.graph import child_specs
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.record import INPUT_TYPES
from guidance_nodes.launcher.record import message_class
from guidance_nodes.launcher.supervisor import Supervisor
from guidance_nodes.ros_support.diagnostics import DiagnosticsWatch
from guidance_nodes.ros_support.diagnostics import outputs_matched
from guidance_nodes.ros_support.transport import ensure_transport_profile


class GraphProbe:
    """The processing graph (or `nodes`) for one rig, with our publishers and listeners."""

    def __init__(self, rig_file: Path, *, nodes: tuple[NodeSpec, ...] = PROCESSING_NODES,
                 overrides: Iterable[str] = (), env: dict[str, str] | None = None,
                 masks: bool = False,
                 log_dir: Path | None = None, backoff_max_s: float = 10.0) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions
        self.node_names = tuple(spec.name for spec in nodes)
        commands = graph_commands(nodes, rig_file=Path(rig_file).resolve(),
                                  overrides=tuple(overrides))
        self.log: list[str] = []                      # the supervisor's lines (deaths, restarts)
        self.supervisor = Supervisor(child_specs(nodes, commands), env=env, startup_s=120.0,
                                     echo=False,
                                     log_dir=log_dir, stop_timeout_s=4.5,
                                     backoff_max_s=backoff_max_s,
                                     log=self.log.append)
        self._rclpy = rclpy
        ensure_transport_profile()
        self._context = rclpy.Context()
        rclpy.init(context=self._context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node('guidance_graph_probe', context=self._context)
        self._lock = threading.Lock()
        self._arrived = threading.Condition(self._lock)
        self.sector_times: dict[int, float] = {}      # stamp -> perf_counter when its sectors came
        self.sector_ranges: dict[int, tuple[float, ...]] = {}
        self.scans: dict[int, tuple[float, ...]] = {}  # stamp -> /free_space/scan's ranges
        # stamp -> the expanded mask's pixels (masks=True)
        self.masks: dict[int, bytes] = {}
        self.commands: list[tuple[float, str]] = []
        self.diagnostics = DiagnosticsWatch(self.node)
        self._publishers = {topic: self.node.create_publisher(message_class(msgtype), topic,
                                                              _reliable(10))
                            for topic, msgtype in INPUT_TYPES.items()}
        self._subscribe(masks)
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self.node)
        self._spinner = threading.Thread(target=self._executor.spin, name='graph-probe',
                                         daemon=True)
        self.supervisor.start()
        self._spinner.start()

    def _subscribe(self, masks: bool) -> None:
        from sensor_msgs.msg import Image
        from sensor_msgs.msg import LaserScan
        from std_msgs.msg import String
        sub = self.node.create_subscription
        sub(LaserScan, topics.GUIDANCE_SECTORS, self._on_sectors, _reliable(100))
        sub(LaserScan, topics.FREE_SPACE_SCAN, self._on_scan, _reliable(100))
        sub(String, topics.GUIDANCE_COMMAND,
            lambda m: self.commands.append((time.perf_counter(), m.data)),
            _reliable(100))
        if masks:
            sub(Image, topics.FLOOR_EXPANDED_MASK, self._on_mask, _reliable(20))

    # -- listening -------------------------------------------------------------------------
    def _on_sectors(self, msg) -> None:
        from msg_adapters import scan_to_ranges
        from msg_adapters import stamp_to_ns
        stamp = stamp_to_ns(msg.header.stamp)
        with self._arrived:
            self.sector_times.setdefault(stamp, time.perf_counter())
            self.sector_ranges.setdefault(stamp, tuple(float(r) for r in scan_to_ranges(msg)))
            self._arrived.notify_all()

    def _on_scan(self, msg) -> None:
        from msg_adapters import stamp_to_ns
        with self._arrived:
            self.scans.setdefault(stamp_to_ns(msg.header.stamp),
                                  tuple(float(r) for r in msg.ranges))
            self._arrived.notify_all()

    def _on_mask(self, msg) -> None:
        from msg_adapters import stamp_to_ns
        with self._arrived:
            self.masks.setdefault(stamp_to_ns(msg.header.stamp), bytes(msg.data))
            self._arrived.notify_all()

    def wait_for(self, predicate, timeout_s: float) -> bool:
        """Until predicate() (called under the probe's lock) holds; False after timeout_s."""
        deadline = time.monotonic() + timeout_s
        with self._arrived:
            while not predicate():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._arrived.wait(min(left, 0.1))
        return True

    def sectors(self, stamp_ns: int, *, timeout_s: float = 5.0) -> tuple[float, ...] | None:
        """
        Return the sectors answering the capture stamped stamp_ns.

        None when none came in time.
        """
        self.wait_for(lambda: stamp_ns in self.sector_ranges, timeout_s)
        with self._lock:
            return self.sector_ranges.get(stamp_ns)

    def values(self) -> dict[str, dict[str, str]]:
        """{node name: its latest /diagnostics KeyValues}."""
        return self.diagnostics.values()

    def rejections(self) -> dict[tuple[str, str, str], int]:
        """{(node, topic, code): inputs rejected so far}, from each node's latest /diagnostics."""
        return {key: count for key, (count, _text) in self.diagnostics.rejections().items()}

    def fresh_diagnostics(self, names: Iterable[str] = (), *, timeout_s: float = 5.0) -> bool:
        """
        Wait for a /diagnostics round from every node (or `names`) stamped after now.

        Now by the wall clock: the nodes run on it.
        """
        wanted = set(names or self.node_names) - set(self.supervisor.unavailable)
        return self.diagnostics.wait_fresh(time.time_ns(), names=wanted, timeout_s=timeout_s)

    def wait_connected(self, name: str, *, timeout_s: float = 30.0) -> bool:
        """
        Wait until node `name` reports every subscriber of its output topics matched.

        It reports them in its /diagnostics 'subscribers'. After a restart, its first outputs would
        otherwise be lost on the way.
        """
        def connected() -> bool:
            return outputs_matched(self.diagnostics.values().get(name, {}),
                                   self.node.count_subscribers)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.fresh_diagnostics([name], timeout_s=max(0.1, deadline
                                                            - time.monotonic())) and connected():
                return True
        return False

    # -- publishing --------------------------------------------------------------------------
    def publish(self, topic: str, msg: Any) -> None:
        """One input message (an rclpy message, or its CDR bytes)."""
        self._publishers[topic].publish(msg)

    def publish_capture(self, capture, stamp_ns: int) -> None:
        """
        Publish a bag capture restamped so that its fisheye frame is stamped stamp_ns.

        The capture is a launcher.bag_source.Capture: infos and depth first, fisheye last. Each
        message keeps its offset from the fisheye frame.
        """
        from guidance_nodes.bag_reading import with_header_stamp
        for message in capture.messages:
            if message.topic in self._publishers:
                self.publish(message.topic, with_header_stamp(message.data, stamp_ns
                                                              + message.stamp_ns
                                                              - capture.stamp_ns))

    def wait_ready(self, *, timeout_s: float = 120.0) -> None:
        """Until every node runs and our inputs reach their subscribers (GuidanceError if not)."""
        from guidance_nodes.launcher.player import ReplayError
        needed = {topics.DEPTH_IMAGE: 1, topics.FISHEYE_IMAGE: 3, topics.FISHEYE_COMPRESSED: 3}
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.supervisor.check()
            wanted = set(self.node_names) - set(self.supervisor.unavailable)
            up = wanted <= set(self.node.get_node_names())
            matched = all(self._publishers[t].get_subscription_count() >= n for t,
                          n in needed.items())
            if up and matched:
                self.supervisor.mark_up(wanted)
                return
            time.sleep(0.1)
        raise ReplayError(f'the graph did not come up within {timeout_s:.0f} s: {self.log[-5:]}')

    # -- the processes ----------------------------------------------------------------------
    def pids(self) -> dict[str, int]:
        return self.supervisor.pids()

    def peak_rss_mb(self) -> dict[str, float]:
        """{node: the peak resident memory of its process so far (VmHWM), MB}."""
        return {name: rss for name, pid in self.pids().items()
                if (rss := _status_mb(pid, 'VmHWM')) is not None}

    def rss_mb(self) -> dict[str, float]:
        """{node: its resident memory now (VmRSS), MB}."""
        return {name: rss for name, pid in self.pids().items()
                if (rss := _status_mb(pid, 'VmRSS')) is not None}

    def close(self) -> None:
        try:
            self.supervisor.stop()
        finally:
            self._executor.shutdown(timeout_sec=2.0)
            self.node.destroy_node()
            self._rclpy.shutdown(context=self._context)
            self._spinner.join(timeout=5.0)

    def __enter__(self) -> 'GraphProbe':
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _reliable(depth: int):
    from rclpy.qos import QoSProfile
    from rclpy.qos import ReliabilityPolicy
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)


def _status_mb(pid: int, key: str) -> float | None:
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith(key + ':'):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError):
        return None
    return None


__all__ = ['GraphProbe']
