"""A node's health on /diagnostics: rates, latency, frames in/out, rejected input and why.

One DiagnosticStatus per NodeHealth, named '<node name>: <name>', hardware_id the node name,
published every period_s. Level is the worse of the level set with set_status and WARN while
input was rejected within the last `warn_hold_s` (so a burst of bad frames shows, then clears).
"""
from __future__ import annotations

import collections
import statistics
import threading
import time
from typing import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from guidance_nodes.ros_support.qos import DIAGNOSTICS_QOS
from guidance_nodes.topics import DIAGNOSTICS

LEVELS = {'ok': 0, 'warn': 1, 'error': 2, 'stale': 3}
_LEVEL_BYTES = {0: DiagnosticStatus.OK, 1: DiagnosticStatus.WARN, 2: DiagnosticStatus.ERROR,
                3: DiagnosticStatus.STALE}
LATENCY_WINDOW = 100        # frames over which latency_ms is a median
RATE_WINDOW_S = 5.0         # rate_hz counts frames of the last few seconds
LOG_THROTTLE_S = 5.0        # a given rejection reason is logged at most once per this


class NodeHealth:
    """Counters and status of one node (or one stage of it), published on /diagnostics."""

    def __init__(self, node: Node, name: str, *, period_s: float = 1.0,
                 warn_hold_s: float | None = None, clock: Callable[[], float] = time.monotonic) -> None:
        self._node = node
        self.name = name
        self.period_s = float(period_s)
        self.warn_hold_s = max(2.0 * self.period_s, 5.0) if warn_hold_s is None else warn_hold_s
        self._clock = clock
        self._lock = threading.Lock()
        self._started = clock()
        self._in_times: collections.deque[float] = collections.deque()
        self._latencies_s: collections.deque[float] = collections.deque(maxlen=LATENCY_WINDOW)
        self.frames_in = 0
        self.frames_out = 0
        self.rejected = 0
        self.last_rejection = ''
        self._last_rejection_time: float | None = None
        self._logged: dict[str, tuple[float, int]] = {}   # reason -> (last logged, suppressed)
        self._level = 0
        self._message = 'starting'
        self._values: dict[str, str] = {}
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS, DIAGNOSTICS_QOS)
        self._timer = node.create_timer(self.period_s, self.publish)

    # -- counting -------------------------------------------------------------------------
    def frame_in(self) -> None:
        """One input frame arrived."""
        now = self._clock()
        with self._lock:
            self.frames_in += 1
            self._in_times.append(now)
            self._trim(now)

    def frame_out(self, latency_s: float) -> None:
        """One input frame was processed and its outputs published, latency_s after arrival."""
        with self._lock:
            self.frames_out += 1
            self._latencies_s.append(float(latency_s))
            if self._message == 'starting':
                self._message = 'running'

    def reject(self, reason: str) -> None:
        """An input frame was refused: counted, shown as the last reason, logged throttled."""
        now = self._clock()
        reason = str(reason)
        with self._lock:
            self.rejected += 1
            self.last_rejection = reason
            self._last_rejection_time = now
            last, suppressed = self._logged.get(reason, (None, 0))
            due = last is None or now - last >= LOG_THROTTLE_S
            self._logged[reason] = (now, 0) if due else (last, suppressed + 1)
        if due:
            more = f' ({suppressed} more since last report)' if suppressed else ''
            self._node.get_logger().warning(f'rejected input: {reason}{more}')

    def set_status(self, level: str, message: str) -> None:
        """Base level ('ok' | 'warn' | 'error') and message, e.g. ('error', 'camera unplugged')."""
        if level not in LEVELS:
            raise ValueError(f'level must be one of {", ".join(LEVELS)}, got {level!r}')
        with self._lock:
            changed = LEVELS[level] != self._level
            self._level, self._message = LEVELS[level], str(message)
        if changed:
            self.publish()

    def set_value(self, key: str, value: object) -> None:
        """An extra KeyValue shown with the status (e.g. 'plane_height_m')."""
        with self._lock:
            self._values[str(key)] = str(value)

    def set_values(self, values: dict[str, object]) -> None:
        """Several extra KeyValues at once (e.g. a CapturePairing's counts)."""
        with self._lock:
            self._values.update((str(k), str(v)) for k, v in values.items())

    # -- reporting ------------------------------------------------------------------------
    def _trim(self, now: float) -> None:
        while self._in_times and now - self._in_times[0] > RATE_WINDOW_S:
            self._in_times.popleft()

    def rate_hz(self) -> float:
        """Input frames per second over the last RATE_WINDOW_S (or since start)."""
        now = self._clock()
        with self._lock:
            self._trim(now)
            span = min(RATE_WINDOW_S, now - self._started)
            return len(self._in_times) / span if span > 0 else 0.0

    def latency_ms(self) -> float | None:
        """Median latency of the last LATENCY_WINDOW frames, None before the first."""
        with self._lock:
            return statistics.median(self._latencies_s) * 1e3 if self._latencies_s else None

    def status(self) -> DiagnosticStatus:
        """The DiagnosticStatus as it would be published now."""
        now = self._clock()
        rate, latency = self.rate_hz(), self.latency_ms()
        with self._lock:
            level, message = self._level, self._message
            recent = (self._last_rejection_time is not None
                      and now - self._last_rejection_time <= self.warn_hold_s)
            if recent:
                level = max(level, LEVELS['warn'])
                message = f'{message}; rejecting input: {self.last_rejection}'
            values = {'rate_hz': f'{rate:.2f}',
                      'latency_ms': 'n/a' if latency is None else f'{latency:.1f}',
                      'frames_in': str(self.frames_in), 'frames_out': str(self.frames_out),
                      'rejected': str(self.rejected), 'last_rejection': self.last_rejection,
                      **self._values}
        node_name = self._node.get_name()
        return DiagnosticStatus(level=_LEVEL_BYTES[level], name=f'{node_name}: {self.name}',
                                message=message, hardware_id=node_name,
                                values=[KeyValue(key=k, value=v) for k, v in values.items()])

    def publish(self) -> None:
        """Publish the status now (the timer does this every period_s)."""
        msg = DiagnosticArray(status=[self.status()])
        msg.header.stamp = self._node.get_clock().now().to_msg()
        try:
            self._publisher.publish(msg)
        except Exception:   # context already shut down while stopping: nothing to report to
            if self._node.context.ok():
                raise

    def destroy(self) -> None:
        """Stop the timer and the publisher."""
        self._node.destroy_timer(self._timer)
        self._node.destroy_publisher(self._publisher)
