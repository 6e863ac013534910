# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Publish a bag's captures into a running graph and watch /guidance/sectors answer them.

The Player lives on one rclpy node of the launcher. It publishes the serialized bag messages as
they are (Publisher.publish(bytes)), at the recorded timing divided by a rate (with /clock) or in
lockstep (the next capture only once /guidance/sectors carried the previous capture's stamp, or
after a timeout that counts it as dropped). It also taps the output topics for a recorder.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
import threading
import time

from guidance_nodes import topics
from guidance_nodes.bag_reading import BagMessage
from guidance_nodes.bag_reading import header_stamp_ns
from guidance_nodes.errors import GuidanceError
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.progress import ProgressBar
from guidance_nodes.launcher.progress import ReplayStats
from guidance_nodes.launcher.progress import RESEND_AFTER_S
from guidance_nodes.launcher.record import LATCHED_TOPICS
from guidance_nodes.launcher.record import message_class
from guidance_nodes.launcher.record import recording_qos
from guidance_nodes.ros_support.diagnostics import DiagnosticsWatch
from guidance_nodes.ros_support.diagnostics import outputs_matched
from guidance_nodes.ros_support.diagnostics import rejections_since

_WAIT_S = 0.05
# how long wait_ready waits for the nodes' outputs to match the graph's readers
CONNECT_WAIT_S = 5.0
_NOT_GRAPH_TOPICS = ('/rosout', '/parameter_events', '/diagnostics')


class ReplayError(GuidanceError):
    """The graph did not come up, or the replay cannot go on."""


class _Answers:
    """Receive times of /guidance/sectors stamps, waited on by the replay loop."""

    def __init__(self):
        self._cond = threading.Condition()
        self._times: dict[int, float] = {}

    def add(self, stamp_ns: int) -> None:
        with self._cond:
            self._times.setdefault(stamp_ns, time.perf_counter())
            self._cond.notify_all()

    def wait_for(self, stamp_ns: int, timeout_s: float, stop: threading.Event) -> float | None:
        deadline = time.perf_counter() + timeout_s
        with self._cond:
            while stamp_ns not in self._times:
                left = deadline - time.perf_counter()
                if left <= 0 or stop.is_set():
                    return None
                self._cond.wait(min(left, _WAIT_S * 2))
            return self._times[stamp_ns]

    def get(self, stamp_ns: int) -> float | None:
        with self._cond:
            return self._times.get(stamp_ns)

    def __len__(self) -> int:
        with self._cond:
            return len(self._times)

    def clear(self) -> None:
        with self._cond:
            self._times.clear()


class _SimClock:
    """
    Publishes /clock at 20 Hz, advancing at `rate` times wall time from the first stamp.

    The nodes' timers thus keep running between frames and after the last one (as rosbag2 play
    does).

    Every /clock message wakes every node (its TimeSource and timers): at 50 Hz plus one per input
    message (~140 Hz with a 30 Hz depth camera) that cost the graph ~25 % of a core.
    """

    PERIOD_S = 0.05

    def __init__(self, publish: Callable[[int], None], rate: float):
        self._publish, self._rate = publish, rate
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def start(self, first_stamp_ns: int, start_s: float) -> None:
        def run() -> None:
            while not self._stop.wait(self.PERIOD_S):
                self._publish(first_stamp_ns + int((time.perf_counter() - start_s) * self._rate
                                                   * 1e9))
        self._thread = threading.Thread(target=run, name='sim-clock', daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()


class Player:
    """Publishers for the input topics, a /guidance/sectors watch and taps of the output topics."""

    def __init__(self, node, *, input_types: dict[str, str], tap_types: dict[str, str]
                 | None = None):
        from rclpy.qos import QoSProfile
        from rclpy.qos import ReliabilityPolicy
        from rosgraph_msgs.msg import Clock
        self.node = node
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.publishers = {topic: node.create_publisher(message_class(msgtype), topic, qos)
                           for topic, msgtype in input_types.items()}
        self._clock_pub = node.create_publisher(Clock, '/clock', 10)
        self._clock_type, self._clock_lock, self._clock_ns = Clock, threading.Lock(), 0
        self.answers = _Answers()
        # what the nodes rejected, per bag (the summary)
        self.diagnostics = DiagnosticsWatch(node)
        self._sectors = node.create_subscription(
            message_class('sensor_msgs/msg/LaserScan'), topics.GUIDANCE_SECTORS, self._on_sectors,
            recording_qos(), raw=True)
        self._sink = None
        # the last message of each latched topic (/tf_static)
        self._latched: dict[str, bytes] = {}
        self._sink_lock = threading.Lock()
        self._taps = [node.create_subscription(message_class(msgtype), topic, self._tap(topic),
                                               recording_qos(topic),
                                               raw=True)
                      for topic, msgtype in (tap_types or {}).items()]
        self.tapped = 0

    @property
    def sink(self):
        """Return an object with write(topic, data), e.g. a BagRecorder, or None."""
        return self._sink

    @sink.setter
    def sink(self, sink) -> None:
        # A latched message came once, when the tap matched the graph: every new sink gets it too.
        with self._sink_lock:
            self._sink = sink
            for topic, data in self._latched.items():
                self._write(sink, topic, data)

    # -- graph readiness --------------------------------------------------------------------
    def wait_ready(self, *, node_names: Iterable[str], input_topics: Iterable[str],
                   fisheye_topic: str,
                   check: Callable[[], None], stop: threading.Event, timeout_s: float,
                   need_sectors: bool, settle_s: float = 1.0,
                   mark_up: Callable[[set[str]], None] = lambda _names: None,
                   unavailable: Callable[[], Iterable[str]] = lambda: ()) -> None:
        """
        Wait until every graph node is up and our publishers and taps matched the graph.

        Every node but side branches that could not start (`unavailable`); ReplayError on timeout.
        """
        deadline = time.monotonic() + timeout_s
        stable_since, last, ready_since = None, None, None
        while not stop.is_set():
            check()
            wanted = set(node_names) - set(unavailable())
            missing = sorted(wanted - set(self.node.get_node_names()))
            state = self._match_state(input_topics)
            matched = all(mine == graph for mine, graph in state.values())
            ok = (not missing and matched and state.get(fisheye_topic, (0, 0))[0] >= 1
                  and (not need_sectors or self._sectors.get_publisher_count() >= 1))
            now = time.monotonic()
            # And the nodes' own outputs matched the graph's readers (a first capture's depth mask
            # published before floor_expansion matched it is lost: 'no floor seen', its resend then
            # refused as a duplicate stamp); not forever: a killed process's reader can linger.
            waited = ok and ready_since is not None and now - ready_since > CONNECT_WAIT_S
            ready_since = (ready_since or now) if ok else None
            ok = ok and (waited or self._outputs_matched(wanted))
            if ok and state == last:
                stable_since = stable_since or now
                if now - stable_since >= settle_s:
                    # only now: a node that fails in its constructor was briefly 'seen'
                    mark_up(wanted)
                    return
            else:
                stable_since = None
            last = state
            if now > deadline:
                why = (
                    f'nodes not up: {", ".join(missing)}'
                    if missing
                    else (
                        f'{fisheye_topic} has no subscriber'
                        if state.get(fisheye_topic, (0, 0))[0] < 1
                        else (
                            'nothing publishes /guidance/sectors'
                            if need_sectors and self._sectors.get_publisher_count() < 1
                            else f'topics still connecting: {state}')
                    )
                )
                raise ReplayError(f'the graph did not come up within {timeout_s:.0f} s ({why})')
            time.sleep(_WAIT_S * 2)

    def _outputs_matched(self, names: set[str]) -> bool:
        """
        Tell whether every node's outputs matched as many readers as the graph has.

        A node's outputs are those in its /diagnostics 'subscribers'.
        """
        values = self.diagnostics.values()
        return all(outputs_matched(values.get(name, {}), self.node.count_subscribers,
                                   ignore=_NOT_GRAPH_TOPICS)
                   for name in names)

    def _match_state(self, input_topics: Iterable[str]) -> dict[str, tuple[int, int]]:
        """
        Return {topic: (matched by us, present in the graph)} for inputs and taps.

        For inputs those are subscribers, for taps publishers.
        """
        state = {t: (self.publishers[t].get_subscription_count(), self.node.count_subscribers(t))
                 for t in input_topics}
        for tap in self._taps:
            state[tap.topic_name] = (tap.get_publisher_count(),
                                     self.node.count_publishers(tap.topic_name))
        return state

    # -- playing ------------------------------------------------------------------------------
    def play(self, source: BagSource, *, lockstep: bool, rate: float, answer_timeout_s: float,
             stop: threading.Event, check: Callable[[], None], max_captures: int | None = None,
             pair_tolerance_s: float = 0.04, progress: bool = True) -> ReplayStats:
        """
        Replay one bag.

        Returns what was answered and dropped. BagError if the bag breaks midway.
        """
        self.answers.clear()
        self._clock_ns = 0     # a new bag may start earlier than the last one ended
        stats = ReplayStats(bag=source.path.name, started_unix_s=time.time())
        rejected_before = self.diagnostics.rejections()
        total = min(source.fisheye_count, max_captures) if max_captures else source.fisheye_count
        bar = ProgressBar(total, label=source.path.name) if progress else None
        sent: list[tuple[int, float]] = []        # (fisheye stamp, publish time) in rate mode
        start_s = time.perf_counter()
        first_stamp_ns: int | None = None
        clock = None if lockstep else _SimClock(self._publish_clock, rate)
        try:
            for capture in source.captures(pair_tolerance_s=pair_tolerance_s,
                                           max_captures=max_captures):
                if stop.is_set():
                    stats.interrupted = True
                    break
                check()
                # when the capture's first message went out: latencies count from there
                sent_s = None
                for msg in capture.messages:
                    if clock is not None:
                        if first_stamp_ns is None:
                            first_stamp_ns = msg.stamp_ns
                            clock.start(first_stamp_ns, start_s)
                        if not self._sleep_until(start_s + (msg.stamp_ns
                                                            - first_stamp_ns) / 1e9 / rate, stop):
                            break
                        self._catch_up_clock(msg.stamp_ns)
                    now_s = time.perf_counter()
                    sent_s = sent_s or now_s
                    stats.sent_s.setdefault(msg.stamp_ns, now_s)
                    self._publish(msg)
                if not capture.has_fisheye or stop.is_set():
                    continue
                stats.captures_in += 1
                if lockstep:
                    got = self._wait_or_resend(capture, stats, answer_timeout_s, stop)
                    self._count(stats, capture.stamp_ns, sent_s, got, answer_timeout_s)
                else:
                    sent.append((capture.stamp_ns, sent_s))
                    # for the progress bar; counted exactly at the end
                    stats.answered = len(self.answers)
                stats.wall_s = time.perf_counter() - start_s
                if bar:
                    bar.update(stats)
            if not lockstep:
                self._collect(stats, sent, answer_timeout_s, stop)
        finally:
            if clock is not None:
                clock.stop()
            stats.wall_s = time.perf_counter() - start_s
            stats.ended_unix_s = time.time()
            stats.damage = source.damage
            if bar:
                bar.update(stats)
                bar.finish()
        stats.rejected = self._rejected_since(rejected_before, lockstep, stop)
        return stats

    def _rejected_since(self, before: dict, lockstep: bool, stop: threading.Event) -> dict:
        """
        Return what the nodes rejected while the bag played.

        Their /diagnostics once a round came after its end (nodes publish every second; in sim time
        the round is stamped by the bag's clock).
        """
        if not stop.is_set():
            since = time.time_ns() if lockstep else self._clock_ns
            self.diagnostics.wait_fresh(since, timeout_s=2.5)
        return rejections_since(before, self.diagnostics.rejections())

    def _wait_or_resend(self, capture, stats: ReplayStats, timeout_s: float,
                        stop: threading.Event) -> float | None:
        """
        Lockstep: the answer time of a capture, publishing it once more if it is slow to come.

        A message can be lost while the graph's own connections (node to node) are still being
        matched, just after a start or a node restart; one resend recovers it and is counted.
        """
        first_wait_s = min(RESEND_AFTER_S, timeout_s)
        got = self.answers.wait_for(capture.stamp_ns, first_wait_s, stop)
        if got is not None or stop.is_set() or timeout_s <= first_wait_s:
            return got
        stats.resent += 1
        for msg in capture.messages:
            self._publish(msg)
        return self.answers.wait_for(capture.stamp_ns, timeout_s - first_wait_s, stop)

    def flush(self, *, quiet_s: float = 0.5, max_s: float = 5.0) -> None:
        """
        Wait until the outputs (not /diagnostics) have been quiet for quiet_s.

        Then the last ones have arrived.
        """
        deadline = time.monotonic() + max_s
        last, since = self.tapped, time.monotonic()
        while time.monotonic() < deadline:
            time.sleep(_WAIT_S)
            if self.tapped != last:
                last, since = self.tapped, time.monotonic()
            elif time.monotonic() - since >= quiet_s:
                return

    def close(self) -> None:
        for sub in (self._sectors, *self._taps):
            self.node.destroy_subscription(sub)

    # -- internals ----------------------------------------------------------------------------
    def _publish(self, msg: BagMessage) -> None:
        self.publishers[msg.topic].publish(msg.data)

    def _catch_up_clock(self, stamp_ns: int) -> None:
        """
        Publish /clock at stamp_ns when the clock thread lags it by more than its period.

        That happens on a busy machine: a message is never further 'in the future' than that.
        """
        if stamp_ns > self._clock_ns + int(_SimClock.PERIOD_S * 1e9):
            self._publish_clock(stamp_ns)

    def _publish_clock(self, stamp_ns: int) -> None:
        """/clock, never going back (the frame loop and the clock thread both publish)."""
        with self._clock_lock:
            self._clock_ns = max(self._clock_ns, stamp_ns)
            msg = self._clock_type()
            msg.clock.sec, msg.clock.nanosec = divmod(self._clock_ns, 1_000_000_000)
            self._clock_pub.publish(msg)

    def _on_sectors(self, data: bytes) -> None:
        try:
            self.answers.add(header_stamp_ns(data))
        except ValueError:
            pass

    def _tap(self, topic: str):
        # comes every second whatever happens: not an answer
        periodic = topic == topics.DIAGNOSTICS
        # comes once, not per capture: not an answer either
        latched = topic in LATCHED_TOPICS

        def on_message(data: bytes) -> None:
            if latched:
                with self._sink_lock:
                    self._latched[topic] = data
                    self._write(self._sink, topic, data)
                return
            if not periodic:
                self.tapped += 1
            self._write(self._sink, topic, data)
        return on_message

    def _write(self, sink, topic: str, data: bytes) -> None:
        if sink is None:
            return
        try:
            sink.write(topic, data)
        except Exception as err:   # never let a recording problem stop the executor
            self.node.get_logger().error(f'recording {topic}: {err}', throttle_duration_sec=5.0)

    @staticmethod
    def _count(stats: ReplayStats, stamp_ns: int, sent_s: float, got_s: float | None,
               timeout_s: float) -> None:
        if got_s is not None and got_s - sent_s <= timeout_s:
            stats.answered += 1
            stats.latencies_s.append(max(0.0, got_s - sent_s))
        else:
            stats.dropped += 1
            stats.dropped_stamps_ns.append(stamp_ns)

    def _collect(self, stats: ReplayStats, sent: list[tuple[int, float]], timeout_s: float,
                 stop: threading.Event) -> None:
        """Rate mode: wait for the last answers, then count every capture answered or dropped."""
        if sent:
            self.answers.wait_for(sent[-1][0], max(0.0, sent[-1][1] + timeout_s
                                                   - time.perf_counter()), stop)
        stats.answered = 0
        for stamp_ns, sent_s in sent:
            self._count(stats, stamp_ns, sent_s, self.answers.get(stamp_ns), timeout_s)

    @staticmethod
    def _sleep_until(target_s: float, stop: threading.Event) -> bool:
        while not stop.is_set():
            left = target_s - time.perf_counter()
            if left <= 0:
                return True
            time.sleep(min(left, _WAIT_S))
        return False
