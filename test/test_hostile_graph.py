# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The real multi-process graph attacked as a hostile user would (issue 16).

One start for every attack.

The processing nodes run as `guidance-launch live` runs them (drivers skipped, a publisher of our
own: launcher.graph_probe), fed with indoor1_natural's captures restamped 1 s apart. First the
answer to a capture without floor, then pass A: the ten captures alone (after floor_plane is killed
and restarted, so that its RANSAC starts afresh); pass B: the same captures (floor_plane killed
again) with every kind of bad input many times between them. Asserted: no node dies; every bad
input is reported on /diagnostics by topic and reason, exactly as many as were sent; each good
capture is answered exactly as in pass A (sectors, expanded mask); a capture whose image is bad is
answered as one without floor (every sector 0, every scan range NaN). Then every node is killed in
turn (restarted, the graph answers again) and the graph is flooded at 5x the camera rate (latency
and memory bounded). tests_report() prints the issue's table with the figures of this run.
"""
from __future__ import annotations

from collections import Counter
import os
import signal
import statistics
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.graph_probe import GraphProbe
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.parameters import PAIR_TOLERANCE
from hostile_inputs import misfit_camera_infos
from hostile_inputs import misfit_depth_messages
from hostile_inputs import misfit_fisheye_messages
from hostile_inputs import unusable_messages
from msg_adapters import array_to_image
from msg_adapters import colour_image_to_bgr
from msg_adapters import make_header
import numpy as np
import pytest

BAG = paths.bags_dir() / 'indoor1_natural'
RIG = load_rig(BAG / 'rig.yaml')
S = 1_000_000_000
MS = 1_000_000
GAP_NS = S                       # between good captures: every depth frame is a full plane search
ANSWER_S = 20.0                  # a capture's sectors come within this (a loaded 2-core machine)
TABLE: dict[str, object] = {}    # figures for the closing table (printed by the last test)


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    probe = GraphProbe(BAG / 'rig.yaml', masks=True, overrides=('speech.enabled:=false',),
                       log_dir=tmp_path_factory.mktemp('hostile_logs'), backoff_max_s=2.0)
    try:
        probe.wait_ready()
        yield probe
    finally:
        probe.close()


@pytest.fixture(scope='module')
def captures():
    found = [c for c in BagSource(BAG).captures() if c.has_fisheye]
    assert len(found) == 10
    return found


class Clock:
    """Stamps that only go forward (each stream's stamps must)."""

    def __init__(self) -> None:
        self.next_ns = (time.time_ns() // S) * S

    def take(self, step_ns: int = GAP_NS) -> int:
        stamp, self.next_ns = self.next_ns, self.next_ns + step_ns
        return stamp


@pytest.fixture(scope='module')
def clock():
    return Clock()


def _answered(graph: GraphProbe, stamp: int) -> bool:
    """Its sectors, expanded mask and scan came (called under the probe's lock)."""
    return stamp in graph.sector_ranges and stamp in graph.masks and stamp in graph.scans


def _answer(graph: GraphProbe, stamp: int) -> tuple[tuple[float, ...], bytes]:
    assert graph.wait_for(lambda: _answered(graph, stamp),
                          ANSWER_S), f'capture {stamp} unanswered; {graph.log[-3:]}'
    return graph.sector_ranges[stamp], graph.masks[stamp]


def _says_no_floor(graph: GraphProbe, stamp: int) -> bool:
    """Tell whether the answer says no floor: every sector 0, every scan range NaN (REP 117)."""
    return all(s == 0.0 for s in graph.sector_ranges[stamp]) and all(np.isnan(graph.scans[stamp]))


def _no_floor_capture(graph: GraphProbe, capture, stamp: int, timeout_s: float = ANSWER_S):
    """
    Send a capture whose depth is all zero (no floor); tell whether it was answered in time.

    floor_plane's RANSAC and tracker are not touched.
    """
    zeros = array_to_image(np.zeros((RIG.depth.height, RIG.depth.width), np.uint16), '16UC1',
                           make_header(stamp, topics.DEPTH_FRAME))
    graph.publish(topics.DEPTH_IMAGE, zeros)
    graph.publish(topics.FISHEYE_COMPRESSED, _fisheye_of(capture, stamp))
    return graph.wait_for(lambda: _answered(graph, stamp), timeout_s)


def _restart_floor_plane(graph: GraphProbe, captures, clock) -> None:
    """
    SIGKILL floor_plane (its RANSAC starts afresh); wait until the graph answers through it again.

    The wait sends captures without floor, which leave its state as it is.
    """
    pid, restarts = graph.pids()['floor_plane'], graph.supervisor.restarts['floor_plane']
    os.kill(pid, signal.SIGKILL)
    assert graph.wait_for(lambda: graph.supervisor.restarts['floor_plane'] > restarts,
                          30.0), graph.log[-3:]
    graph.wait_ready()
    assert graph.wait_connected(
        'floor_plane'
    ), f"floor_plane's outputs are not matched: {graph.values()}"
    deadline = time.monotonic() + 60.0
    while not _no_floor_capture(graph, captures[0], clock.take(), timeout_s=2.0):
        assert (
            time.monotonic() < deadline
        ), f'no answer after floor_plane restarted: {graph.log[-3:]}'


@pytest.fixture(scope='module')
def no_floor(graph, captures, clock):
    """
    Return the sectors of a capture whose depth sees no floor (all zero), after a warm-up.

    The warm-up: the first messages after a start can be lost while the nodes' own connections
    are being matched.
    """
    deadline = time.monotonic() + 90.0
    while (
            not graph.wait_for(lambda: stamp in graph.sector_ranges, 2.0)
            if graph.publish_capture(captures[0], stamp := clock.take()) is None else True):
        assert time.monotonic() < deadline, f'the graph never answered: {graph.log[-3:]}'
    stamp = clock.take()
    assert _no_floor_capture(graph, captures[0], stamp)
    sectors, mask = _answer(graph, stamp)
    assert _says_no_floor(graph, stamp) and not any(mask), (sectors, graph.scans[stamp][:5])
    return sectors


def _fisheye_of(capture, stamp: int):
    from guidance_nodes.bag_reading import with_header_stamp
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import CompressedImage
    message = next(m for m in capture.messages if m.topic == topics.FISHEYE_COMPRESSED)
    return deserialize_message(with_header_stamp(message.data, stamp), CompressedImage)


@pytest.fixture(scope='module')
def pass_a(graph, captures, clock, no_floor):
    """Pass A: the captures alone, floor_plane freshly started."""
    _restart_floor_plane(graph, captures, clock)
    before = graph.rejections()
    answers = []
    for capture in captures:
        graph.publish_capture(capture, stamp := clock.take())
        answers.append(_answer(graph, stamp))
    graph.fresh_diagnostics()
    assert _new_rejections(graph, before) == {}                 # the good captures are all good
    return answers


def _new_rejections(graph: GraphProbe, before: dict) -> dict:
    return {key: n - before.get(key, 0) for key, n in graph.rejections().items()
            if n > before.get(key, 0)}


def _attack_gap(graph: GraphProbe, capture, stamp: int, rng, sent: Counter,
                no_floor) -> list[float]:
    """
    Send every kind of bad input after the good capture stamped `stamp`.

    Returns the worst answers' sectors.
    """
    bgr = np.array(colour_image_to_bgr(_fisheye_of(capture, stamp)))
    worst, offset, last_compressed = [], 5, stamp
    rig_size = (RIG.fisheye.width, RIG.fisheye.height)
    for code, attacks in (('unusable_image', unusable_messages(bgr, rng)),
                          ('bad_image', misfit_fisheye_messages(rig_size, rng))):
        for _kind, topic, make in attacks:
            # pairs with this capture's depth outputs (within 40 ms)
            bad = stamp + offset * MS
            offset += 1
            graph.publish(topic, make(bad))
            sent[('floor_expansion', topic, code)] += 1
            last_compressed = bad if topic == topics.FISHEYE_COMPRESSED else last_compressed
            sectors, mask = _answer(graph, bad)
            assert not any(mask), _kind
            assert _says_no_floor(graph, bad), (_kind, sectors, graph.scans[bad][:5])
            worst.append(max(sectors))
    _send_refused_inputs(graph, capture, stamp, offset, last_compressed, sent)
    return worst


def _send_refused_inputs(graph: GraphProbe, capture, stamp: int, offset: int, last_compressed: int,
                         sent: Counter) -> None:
    """
    Send inputs no node answers.

    Bad stamps, depth frames and camera_info that do not fit the rig.
    """
    from guidance_nodes.bag_reading import with_header_stamp
    depth = next(m for m in capture.messages if m.topic == topics.DEPTH_IMAGE)
    bad_stamps = {'stamp_zero': 0, 'stamp_negative': -5 * S, 'stamp_out_of_order': stamp - 300
                  * MS,
                  'stamp_ahead': time.time_ns() + 730 * 86_400 * S}
    for code, bad in bad_stamps.items():
        graph.publish(topics.DEPTH_IMAGE, with_header_stamp(depth.data, bad))
        graph.publish(topics.FISHEYE_COMPRESSED, _fisheye_of(capture, bad))
        sent[('floor_plane', topics.DEPTH_IMAGE, code)] += 1
        sent[('floor_expansion', topics.FISHEYE_COMPRESSED, code)] += 1
    # the capture's own stamp
    graph.publish(topics.DEPTH_IMAGE, with_header_stamp(depth.data, stamp))
    graph.publish(topics.FISHEYE_COMPRESSED, _fisheye_of(capture, last_compressed))
    sent[('floor_plane', topics.DEPTH_IMAGE, 'stamp_duplicate')] += 1
    sent[('floor_expansion', topics.FISHEYE_COMPRESSED, 'stamp_duplicate')] += 1
    for i, (_kind, make) in enumerate(misfit_depth_messages((RIG.depth.width, RIG.depth.height))):
        graph.publish(topics.DEPTH_IMAGE, make(stamp + (offset + i) * MS))
        sent[('floor_plane', topics.DEPTH_IMAGE, 'bad_depth')] += 1
    for node, topic, intrinsics in (('floor_plane', topics.DEPTH_INFO, RIG.depth),
                                    ('floor_expansion', topics.FISHEYE_INFO, RIG.fisheye)):
        for _kind, make in misfit_camera_infos(intrinsics):
            graph.publish(topic, make(stamp + offset * MS))
            sent[(node, topic, 'bad_camera_info')] += 1


def test_bad_inputs_between_good_captures_are_reported_and_change_no_answer(
    graph, captures, clock, no_floor, pass_a
):
    _restart_floor_plane(graph, captures, clock)
    before, deaths = graph.rejections(), len(graph.supervisor.deaths)
    shed_before = _shed(graph)
    rng = np.random.default_rng(16)
    sent: Counter = Counter()
    worst: list[float] = []
    for k, capture in enumerate(captures):
        graph.publish_capture(capture, stamp := clock.take())
        sectors, mask = _answer(graph, stamp)
        assert sectors == pass_a[k][0] and mask == pass_a[k][1], (k, sectors, pass_a[k][0])
        if k < len(captures) - 1:
            worst += _attack_gap(graph, capture, stamp, rng, sent, no_floor)
    graph.fresh_diagnostics()
    got = _new_rejections(graph, before)
    # The misfit depth frames come three at once: floor_plane's bounded queue may drop one
    # (counted).
    shed = _shed(graph) - shed_before
    depth_key = ('floor_plane', topics.DEPTH_IMAGE, 'bad_depth')
    assert sent[depth_key] - shed <= got.get(depth_key, 0) <= sent[depth_key], (got, shed)
    got[depth_key] = sent[depth_key]
    assert {key: got.get(key, 0) for key in sent} == dict(sent)
    assert len(graph.supervisor.deaths) == deaths, graph.log      # no crash
    by_code: Counter = Counter()
    for (_node, _topic, code), n in sent.items():
        by_code[code] += n
    TABLE['bad inputs sent (each reported, none crashed a node)'] = dict(sorted(by_code.items()))
    TABLE['bad-image answers: largest sector (m)'] = max(worst)
    TABLE['good captures answered as without'] = f'{len(captures)} of {len(captures)}'


def _shed(graph: GraphProbe) -> int:
    """
    Count the frames the critical path dropped under load so far.

    In floor_plane's and floor_expansion's queues.
    """
    graph.fresh_diagnostics(['floor_plane', 'floor_expansion'])
    values = graph.values()
    return sum(int(values.get(n, {}).get('dropped_overload', 0))
               for n in ('floor_plane', 'floor_expansion'))


def _answered_after_kill(graph: GraphProbe, captures, clock, name: str) -> tuple[float, int]:
    """
    Kill `name`.

    Publish a capture every 0.25 s until it was restarted and a capture after that is answered:
    (seconds from the kill to that answer, captures sent meanwhile never answered).
    """
    pid, restarts = graph.pids()[name], graph.supervisor.restarts[name]
    killed = time.monotonic()
    os.kill(pid, signal.SIGKILL)
    sent: list[int] = []
    while time.monotonic() - killed < 60.0:
        back = graph.supervisor.restarts[name] > restarts
        graph.publish_capture(captures[len(sent) % len(captures)], stamp := clock.take(250 * MS))
        sent.append(stamp)
        if graph.wait_for(lambda: stamp in graph.sector_ranges, 0.25) and back:
            recovered_s = time.monotonic() - killed
            graph.wait_for(lambda: False, 2.0)               # answers still on their way
            return recovered_s, sum(s not in graph.sector_ranges for s in sent)
    raise AssertionError(f'no answer 60 s after {name} was killed: {graph.log[-3:]}')


def test_every_killed_node_is_restarted_and_the_graph_answers_again(graph, captures, clock,
                                                                    pass_a):
    recovery, shed = {}, {}
    for name in ('floor_expansion', 'free_space', 'guidance', 'floor_plane', 'door_detection',
                 'overlay', 'speech'):
        before = _shed(graph)
        recovery[name] = _answered_after_kill(graph, captures, clock, name)
        assert graph.fresh_diagnostics([name], timeout_s=30.0), f'{name} did not come back'
        shed[name] = _shed(graph) - before
    assert graph.supervisor.failure is None
    assert all(graph.supervisor.restarts[name] >= 1 for name in recovery)
    # The critical path never waits for a side branch: a capture lost while one is down was one the
    # bounded queues shed while the restarting process took the CPU, and was counted.
    assert all(recovery[name][1] <= shed[name] for name in ('door_detection', 'overlay',
                                                            'speech')), (recovery, shed)
    TABLE['recovery after SIGKILL (s, captures lost)'] = {n: (round(s, 1), lost) for n,
                                                          (s, lost) in recovery.items()}


# a flood's answer claiming more than pass A for the same capture: false free space
FLOOD_EXCESS_M = 0.3


def test_a_flood_at_5x_the_camera_rate_is_answered_in_time_with_flat_memory(
    graph, captures, clock, pass_a
):
    """
    15 Hz, then 75 Hz pairs, then 15 Hz: latency, memory and no new free space.

    Each capture's content is sent for a third of a second (the bag's 3 Hz walk). Asserted: latency
    of what is answered, memory, and no free space the same capture did not have in pass A
    (lockstep).
    """
    content: dict[int, int] = {}                     # stamp -> index of the capture sent

    def play(rate_hz: float, seconds: float) -> dict[int, float]:
        sent, period, start = {}, 1.0 / rate_hz, time.perf_counter()
        k = 0
        while (now := time.perf_counter()) - start < seconds:
            if now < start + k * period:
                time.sleep(start + k * period - now)
            stamp = clock.take(int(S / rate_hz))
            sent[stamp], content[stamp] = time.perf_counter(), int(k * period * 3) % len(captures)
            graph.publish_capture(captures[content[stamp]], stamp)
            k += 1
        graph.wait_for(lambda: False, 2.0)
        return sent

    def latencies(sent: dict[int, float]) -> list[float]:
        return [graph.sector_times[s] - t for s, t in sent.items() if s in graph.sector_times]

    def mixed(stamp: int) -> bool:
        """Tell whether a stamp within the pairing tolerance carries another capture's content."""
        return any(content.get(stamp + d * step_ns, content[stamp]) != content[stamp]
                   for d in range(-reach, reach + 1))

    def over_pass_a(stamp: int) -> float:
        return max(a - b for a, b in zip(graph.sector_ranges[stamp], pass_a[content[stamp]][0]))

    def excess(sent: dict[int, float]) -> list[float]:
        return [over_pass_a(s) for s in sent if s in graph.sector_ranges and not mixed(s)]
    # A frame whose own depth frame was thinned or shed pairs with the nearest one within the
    # tolerance (the contract): where this test switches content, that is another capture's depth
    # (a jump no real rig makes in 40 ms, up to the walk's wrap from its end to its start, which
    # once read 4.8 m over pass A), so those frames have no truth here and are left out.
    step_ns = int(S / 75.0)
    reach = int(PAIR_TOLERANCE.default * S) // step_ns
    deaths = len(graph.supervisor.deaths)
    phases = {'15 Hz': play(15.0, 5.0)}
    rss_before = graph.peak_rss_mb()
    phases['75 Hz'] = play(75.0, 8.0)
    rss_after = graph.peak_rss_mb()
    phases['15 Hz after'] = play(15.0, 5.0)
    lat = {name: latencies(sent) for name, sent in phases.items()}
    assert len(graph.supervisor.deaths) == deaths, graph.log[-3:]
    assert all(lat.values()), {name: len(x) for name, x in lat.items()}
    p95 = {name: float(np.percentile(x, 95)) for name, x in lat.items()}
    # what a flood's reception costs, no backlog (bench_flood unloaded: +52 ms at p95; this test
    # under load: up to x1.3, +142 ms)
    assert p95['75 Hz'] <= 1.5 * p95['15 Hz'] + 0.2, p95
    # Not behind once it ends: the second half of the phase after the flood is answered as fast as
    # before it (its first half may still drain what the flood left in flight; under a loaded full
    # suite that once took the whole phase's p95 to 2.0 s against 0.59 s before).
    after = [graph.sector_times[s] - t for s,
             t in sorted(phases['15 Hz after'].items())[len(phases['15 Hz after']) // 2:]
             if s in graph.sector_times]
    assert after and float(np.median(after)) <= 2.0 * p95['15 Hz'] + 0.3, (p95, after)
    assert len(lat['15 Hz after']) >= 0.6 * len(lat['15 Hz']), {name: len(x) for name,
                                                                x in lat.items()}
    ratios = {name: rss_after[name] / rss_before[name] for name in rss_before}
    assert all(r <= 1.5 for r in ratios.values()), ratios
    over = {name: max(excess(sent)) for name, sent in phases.items()}
    assert all(x <= FLOOD_EXCESS_M for x in over.values()), over
    graph.fresh_diagnostics(['floor_expansion', 'floor_plane'])
    values = graph.values()
    assert int(values['floor_plane'].get('skipped_over_rate', 0)) > 0
    TABLE['flood latency median/p95 (ms): 15 Hz, 75 Hz, after'] = [
        (round(1e3 * statistics.median(x)),
         round(1e3 * float(np.percentile(x, 95)))) for x in lat.values()]
    TABLE['flood: answered / sent (15 Hz, 75 Hz, after)'] = [
        f'{len(lat[n])} / {len(phases[n])}' for n in phases
    ]
    TABLE['flood: thinned, dropped by floor_expansion'] = (
        values['floor_expansion'].get('skipped_over_rate'),
        values['floor_expansion'].get('dropped_overload'),)
    TABLE['largest sector over pass A for the same capture (m): 15 Hz, 75 Hz, after'] = [
        round(x, 3) for x in over.values()]
    left_out = [over_pass_a(s) for s in phases['75 Hz'] if s in graph.sector_ranges and mixed(s)]
    TABLE['flood: answers left out of that (content switched within the tolerance), their '
          'largest sector over pass A (m)'] = (len(left_out), round(max(left_out, default=0), 3))
    TABLE['peak RSS MB before -> after flood'] = {n: f'{rss_before[n]:.0f} -> {rss_after[n]:.0f}'
                                                  for n in ratios}


def test_zz_report(graph):
    """The issue's table for this run (pytest -s shows it)."""
    TABLE['node deaths not by our SIGKILL'] = sum(code != -signal.SIGKILL for _name,
                                                  code in graph.supervisor.deaths)
    for key, value in TABLE.items():
        print(f'{key}: {value}')
    assert TABLE['node deaths not by our SIGKILL'] == 0
