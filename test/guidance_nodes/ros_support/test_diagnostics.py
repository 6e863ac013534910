# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""NodeHealth: a real node publishes its health on /diagnostics; counters, levels, throttling."""
from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from guidance_nodes.ros_support.diagnostics import LOG_THROTTLE_S
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.qos import DIAGNOSTICS_QOS
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from ros_support_helpers import spin_until
from ros_support_helpers import start_peer
from ros_support_helpers import stop

REJECT_REASON = 'depth image 320x240 does not match the rig (640x480)'


def values_of(status) -> dict:
    return {kv.key: kv.value for kv in status.values}


def test_peer_publishes_health(context):
    listener = Node('diagnostics_listener', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(listener)
    statuses = []
    listener.create_subscription(DiagnosticArray, '/diagnostics',
                                 lambda m: statuses.extend(m.status), DIAGNOSTICS_QOS)
    proc = start_peer()
    try:
        assert spin_until(
            executor,
            lambda: sum(s.name == 'runner_peer: peer' for s in statuses) >= 8,
            timeout_s=25,
        ), (
            'no diagnostics from the peer:'
            f' {proc.stderr.read1() if proc.poll() is not None else ""}')
    finally:
        stop(proc)
        executor.shutdown()
        listener.destroy_node()
    mine = [s for s in statuses if s.name == 'runner_peer: peer']
    last = mine[-1]
    kv = values_of(last)
    assert last.hardware_id == 'runner_peer'
    assert last.level == DiagnosticStatus.WARN                     # every third frame rejected
    assert REJECT_REASON in last.message and kv['last_rejection'] == REJECT_REASON
    assert set(kv) >= {'rate_hz', 'latency_ms', 'frames_in', 'frames_out', 'rejected',
                       'last_rejection'}
    assert float(kv['latency_ms']) == pytest.approx(12.0)
    # 20 Hz nominal, on a loaded machine
    assert 5.0 < float(kv['rate_hz']) < 30.0
    frames_in = [int(values_of(s)['frames_in']) for s in mine]
    assert frames_in == sorted(frames_in) and frames_in[-1] > frames_in[0]
    f_in, f_out, rejected = (int(kv[k]) for k in ('frames_in', 'frames_out', 'rejected'))
    assert f_in == f_out + rejected and rejected >= 1


class FakeClock:

    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


class Recorder:

    def __init__(self) -> None:
        self.warnings: list[str] = []

    def warning(self, text: str) -> None:
        self.warnings.append(text)

    warn = warning

    def info(self, text: str) -> None:
        pass


@pytest.fixture
def health(context):
    node = Node('health_unit', context=context)
    recorder = Recorder()
    node.get_logger = lambda: recorder
    clock = FakeClock()
    health = NodeHealth(node, 'stage', period_s=1.0, clock=clock)
    yield health, clock, recorder
    health.destroy()
    node.destroy_node()


def test_rate_latency_and_levels(health):
    h, clock, _ = health
    s = h.status()
    assert s.level == DiagnosticStatus.OK and values_of(s)['latency_ms'] == 'n/a'
    for i in range(50):                       # 10 Hz for 5 s
        clock.now += 0.1
        h.frame_in()
        h.frame_out(0.001 * (i % 5 + 1))      # 1..5 ms, median 3 ms
    kv = values_of(h.status())
    assert float(kv['rate_hz']) == pytest.approx(10.0, rel=0.05)
    assert float(kv['latency_ms']) == pytest.approx(3.0)
    assert (kv['frames_in'], kv['frames_out'], kv['rejected']) == ('50', '50', '0')
    h.reject('bad encoding yuv422')
    s = h.status()
    assert s.level == DiagnosticStatus.WARN and 'bad encoding yuv422' in s.message
    clock.now += h.warn_hold_s + 0.1          # no more bad frames: back to OK, reason kept
    s = h.status()
    assert (
        s.level == DiagnosticStatus.OK and values_of(s)['last_rejection'] == 'bad encoding yuv422'
    )
    h.set_status('error', 'camera unplugged')
    s = h.status()
    assert s.level == DiagnosticStatus.ERROR and s.message == 'camera unplugged'
    clock.now += 10                           # input stopped: rate falls to zero
    assert h.rate_hz() == 0.0
    with pytest.raises(ValueError):
        h.set_status('fine', 'x')


def test_rejections_are_logged_throttled(health):
    h, clock, recorder = health
    for _ in range(100):                      # a flood of bad frames within a second
        clock.now += 0.01
        h.reject('data has 10 bytes, expected 20')
    h.reject('other reason')
    assert recorder.warnings == ['rejected input: data has 10 bytes, expected 20',
                                 'rejected input: other reason']
    clock.now += LOG_THROTTLE_S
    h.reject('data has 10 bytes, expected 20')
    assert (
        recorder.warnings[-1]
        == 'rejected input: data has 10 bytes, expected 20 (99 more since last report)')
    assert h.rejected == 102


def test_set_value_shown(health):
    h, _, _ = health
    h.set_value('plane_height_m', 1.31)
    assert values_of(h.status())['plane_height_m'] == '1.31'
    assert h.status().name == 'health_unit: stage' and h.status().hardware_id == 'health_unit'


def test_rejections_are_throttled_and_counted_by_kind_not_text(health):
    from guidance_nodes.failure import Failure
    from guidance_nodes.failure import Reason
    from guidance_nodes.ros_support.diagnostics import parse_rejections
    h, clock, recorder = health
    # a 20 s flood at 10 Hz, every reason with its own stamp
    for i in range(200):
        clock.now += 0.1
        h.reject(Failure(Reason.NO_IMAGE,
                         f'no fisheye image came for capture {1700000000 + i}; not drawn'))
        # no code: its words are the kind
        h.reject(f'mask {1700000000 + i} waited 1.0 s for its plane')
    h.reject(Failure(Reason.STAMP_ZERO, 'frame stamped 0 (no time): not used'),
             topic='/depth/image_raw')
    logged = [w for w in recorder.warnings if 'no fisheye image came' in w]
    # every 5 s, not 200 times
    assert len(logged) == 4 and '(49 more since last report)' in logged[-1]
    assert len([w for w in recorder.warnings if 'waited' in w]) == 4
    assert (
        recorder.warnings[-1]
        == 'rejected input: bad /depth/image_raw: frame stamped 0 (no time): not used')
    counts = parse_rejections(values_of(h.status()))
    assert counts[('-', 'no_image')][0] == 200 and counts[('/depth/image_raw',
                                                           'stamp_zero')][0] == 1
    assert counts[('-', 'mask # waited # s for its plane')][0] == 200
    assert h.rejected == 401


def test_a_rejection_names_its_topic_as_the_node_resolves_it(context):
    """
    The nodes subscribe by relative names.

    In a namespace, or remapped, the topic said is the real one.
    """
    from guidance_nodes.failure import Failure
    from guidance_nodes.failure import Reason
    from guidance_nodes.ros_support.diagnostics import parse_rejections
    node = Node('health_ns', namespace='robot1', context=context,
                cli_args=['--ros-args', '-r', 'fisheye/image_raw/compressed:=camera/jpeg'])
    health = NodeHealth(node, 'stage')
    try:
        health.reject(Failure(Reason.BAD_DEPTH, 'depth image is 320x240'),
                      topic='/depth/image_raw')
        health.reject(Failure(Reason.STAMP_ZERO, 'stamped 0'),
                      topic='/fisheye/image_raw/compressed')
        counts = parse_rejections(values_of(health.status()))
        assert set(counts) == {('/robot1/depth/image_raw', 'bad_depth'),
                               ('/robot1/camera/jpeg', 'stamp_zero')}
        assert health.last_rejection == 'bad /robot1/camera/jpeg: stamped 0'
    finally:
        health.destroy()
        node.destroy_node()


def test_outputs_matched_compares_each_output_with_the_graphs_readers():
    from guidance_nodes.ros_support.diagnostics import outputs_matched
    graph = {'/floor/plane': 2, '/rosout': 3}
    count = lambda topic: graph.get(topic, 0)   # noqa: E731
    assert outputs_matched({'subscribers': '/floor/plane=2 /tf=0'}, count)
    assert not outputs_matched({'subscribers': '/floor/plane=1'}, count)
    assert not outputs_matched({}, count)                                   # not reported yet
    assert not outputs_matched({'subscribers': '/rosout=0'}, count)
    assert outputs_matched({'subscribers': '/rosout=0'}, count, ignore=('/rosout',))
