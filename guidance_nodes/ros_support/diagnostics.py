# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A node's health on /diagnostics: rates, latency, frames in/out, rejected input and why.

One DiagnosticStatus per NodeHealth, named '<node name>: <name>', hardware_id the node name,
published every period_s. Level is the worse of the level set with set_status and WARN while
input was rejected within the last `warn_hold_s` (so a burst of bad frames shows, then clears).

Rejections are counted per kind: the topic and the reason's code (a failure.Reason, or for a plain
text its words with the figures taken out), one KeyValue each, `rejected: <topic>: <code>` =
`<count>: <last message>` (REJECTED_PREFIX; the replay summary reads them). The log is throttled
per kind too, so messages that carry a stamp or a figure are still throttled. A rejection's topic
is given by its contract name and shown as the node resolves it (its namespace and remappings
applied: '/robot1/depth/image_raw'). `subscribers` lists the node's output topics with the
subscriptions each has matched ('/floor/plane=4 /floor/depth_mask=1'): after a restart, whether the
graph is connected to it again.
"""
from __future__ import annotations

import collections
import re
import statistics
import threading
import time
from typing import Callable

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.ros_support.qos import DIAGNOSTICS_QOS
from guidance_nodes.topics import DIAGNOSTICS
from guidance_nodes.topics import relative
from rclpy.node import Node

LEVELS = {'ok': 0, 'warn': 1, 'error': 2, 'stale': 3}
_LEVEL_BYTES = {0: DiagnosticStatus.OK, 1: DiagnosticStatus.WARN, 2: DiagnosticStatus.ERROR,
                3: DiagnosticStatus.STALE}
LATENCY_WINDOW = 100        # frames over which latency_ms is a median
RATE_WINDOW_S = 5.0         # rate_hz counts frames of the last few seconds
# a given kind of rejection (topic and code) is logged at most once per this
LOG_THROTTLE_S = 5.0
REJECTED_PREFIX = 'rejected: '   # KeyValue 'rejected: <topic>: <code>' = '<count>: <last message>'
# a kind made of a message's words: its first line, at most this long
KIND_CHARS = 80
_OWN_TOPICS = frozenset({DIAGNOSTICS, '/parameter_events', '/rosout'})
_FIGURES = re.compile(r'[-+]?\d[\d.:e+-]*')


def rejection_kind(reason: str | Failure, code: Reason | str | None = None) -> str:
    """
    Return the code a rejection is counted and throttled by.

    The given one, a Failure's, else the text without its figures ('frame 1234 is 3 ms late' and
    'frame 1240 is 5 ms late' are one kind).
    """
    if code is None and isinstance(reason, Failure):
        code = reason.code
    if isinstance(code, Reason):
        return code.value
    if code:
        return str(code)
    first_line = str(reason).strip().splitlines()[0] if str(reason).strip() else ''
    return _FIGURES.sub('#', first_line)[:KIND_CHARS].strip()


def rejection_key(topic: str, kind: str) -> str:
    """Return the KeyValue key of one kind of rejection on /diagnostics."""
    return f'{REJECTED_PREFIX}{topic or "-"}: {kind}'


def outputs_matched(values: dict[str, str], graph_count: Callable[[str], int], *,
                    ignore: tuple[str, ...] = ()) -> bool:
    """
    Tell whether each output of a node matched at least graph_count(topic) readers.

    As the node's KeyValues say (its 'subscribers'); topics starting with one of `ignore` are not
    checked. No 'subscribers' yet: False.
    """
    listed = values.get('subscribers')
    if listed is None:
        return False
    pairs = [item.rpartition('=') for item in listed.split()]
    return all(int(n) >= graph_count(topic) for topic, _eq, n in pairs
               if not (ignore and topic.startswith(ignore)))


def parse_rejections(values: dict[str, str]) -> dict[tuple[str, str], tuple[int, str]]:
    """
    Read {(topic, code): (count, last message)} from a status's KeyValues.

    The inverse of the above.
    """
    out = {}
    for key, value in values.items():
        if not key.startswith(REJECTED_PREFIX):
            continue
        topic, _, kind = key[len(REJECTED_PREFIX):].partition(': ')
        count, _, text = value.partition(': ')
        try:
            out[(topic, kind)] = (int(count), text)
        except ValueError:
            continue
    return out


class NodeHealth:
    """Counters and status of one node (or one stage of it), published on /diagnostics."""

    def __init__(self, node: Node, name: str, *, period_s: float = 1.0,
                 warn_hold_s: float | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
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
        self._logged: dict[str, tuple[float, int]] = {}   # kind key -> (last logged, suppressed)
        self._by_kind: dict[str, tuple[int, str]] = {}    # kind key -> (count, last message)
        self._level = 0
        self._message = 'starting'
        self._values: dict[str, str] = {}
        # contract name -> as the node resolves it
        self._topic_names: dict[str, str] = {}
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

    def reject(self, reason: str | Failure, *, code: Reason | str | None = None,
               topic: str = '') -> None:
        """
        Count an input that was refused.

        Counted per kind (topic and code, see rejection_kind), shown as the last reason, logged at
        most once per LOG_THROTTLE_S per kind.
        """
        now = self._clock()
        topic = self._resolved(topic)
        text = f'bad {topic}: {reason}' if topic else str(reason)
        key = rejection_key(topic, rejection_kind(reason, code))
        with self._lock:
            self.rejected += 1
            self.last_rejection = text
            self._last_rejection_time = now
            self._by_kind[key] = (self._by_kind.get(key, (0, ''))[0] + 1, str(reason))
            last, suppressed = self._logged.get(key, (None, 0))
            due = last is None or now - last >= LOG_THROTTLE_S
            self._logged[key] = (now, 0) if due else (last, suppressed + 1)
        if due:
            more = f' ({suppressed} more since last report)' if suppressed else ''
            self._node.get_logger().warning(f'rejected input: {text}{more}')

    def _resolved(self, topic: str) -> str:
        """Return the node's name for a contract topic (the nodes subscribe by relative names)."""
        if not topic or topic in self._topic_names:
            return self._topic_names.get(topic, topic)
        try:
            name = self._node.resolve_topic_name(relative(topic))
        except (
            Exception
        ):  # noqa: BLE001 - a node without a handle (a test's stand-in): the name as given
            name = topic
        self._topic_names[topic] = name
        return name

    def set_status(self, level: str, message: str) -> None:
        """
        Set the base level ('ok' | 'warn' | 'error') and message.

        E.g. ('error', 'camera unplugged').
        """
        if level not in LEVELS:
            raise ValueError(f'level must be one of {", ".join(LEVELS)}, got {level!r}')
        with self._lock:
            changed = LEVELS[level] != self._level
            self._level, self._message = LEVELS[level], str(message)
        if changed:
            self.publish()

    def set_value(self, key: str, value: object) -> None:
        """Set an extra KeyValue shown with the status (e.g. 'plane_height_m')."""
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
        """Return the DiagnosticStatus as it would be published now."""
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
                      **{key: f'{n}: {text}' for key, (n, text) in self._by_kind.items()},
                      **self._values}
        values['subscribers'] = ' '.join(f'{p.topic_name}={p.get_subscription_count()}'
                                         for p in self._node.publishers
                                         if p.topic_name not in _OWN_TOPICS)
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


class DiagnosticsWatch:
    """
    The latest /diagnostics of every node as a listener on `node` receives them (any thread).

    `rejections()` gives each node's rejected inputs by topic and code; `wait_fresh()` waits for a
    round of /diagnostics stamped after a moment (nodes publish every period_s), so that counts
    read then include everything rejected before it.
    """

    def __init__(self, node: Node) -> None:
        self._cond = threading.Condition()
        # node -> status name -> KeyValues
        self._values: dict[str, dict[str, dict[str, str]]] = {}
        # node -> stamp of its latest array
        self._stamps: dict[str, int] = {}
        self._subscription = node.create_subscription(DiagnosticArray, DIAGNOSTICS, self._on_array,
                                                      DIAGNOSTICS_QOS)

    def _on_array(self, msg: DiagnosticArray) -> None:
        stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        with self._cond:
            for status in msg.status:
                self._values.setdefault(status.hardware_id,
                                        {})[status.name] = {kv.key: kv.value
                                                            for kv in status.values}
                self._stamps[status.hardware_id] = stamp
            self._cond.notify_all()

    def nodes(self) -> set[str]:
        with self._cond:
            return set(self._values)

    def values(self) -> dict[str, dict[str, str]]:
        """{node: its latest KeyValues, every status of it merged}."""
        with self._cond:
            return {node: {k: v for status in statuses.values() for k, v in status.items()}
                    for node, statuses in self._values.items()}

    def rejections(self) -> dict[tuple[str, str, str], tuple[int, str]]:
        """{(node, topic, code): (inputs rejected so far, the last message)}."""
        return {(node, topic, code): counted for node, values in self.values().items()
                for (topic, code), counted in parse_rejections(values).items()}

    def wait_fresh(self, since_ns: int, *, names: set[str] | None = None,
                   timeout_s: float = 3.0) -> bool:
        """
        Wait until every node sent /diagnostics stamped at or after since_ns.

        Every node of names, else every node seen.
        """
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                wanted = set(self._values) if names is None else set(names)
                if all(self._stamps.get(n, 0) >= since_ns for n in wanted):
                    return True
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(min(left, 0.1))


def rejections_since(before: dict, after: dict) -> dict[tuple[str, str, str], tuple[int, str]]:
    """
    Return the rejections counted between two DiagnosticsWatch.rejections().

    A node restarted: all of after.
    """
    out = {}
    for key, (count, text) in after.items():
        earlier = before.get(key, (0, ''))[0]
        new = count - earlier if count >= earlier else count
        if new > 0:
            out[key] = (new, text)
    return out
