#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Throughput and latency of the whole multi-process graph, and the cost of moving an image.

    .venv/bin/python benchmarks/bench_graph.py [--bags DIR] [--captures N] [--rate-captures N]
        [--skip-lockstep] [--skip-rate] [--skip-transport] [--tap-all]

1. transport: a 1280x960 bgr8 Image sent to another process and back (median ms one way),
   as serialized bytes (what replay does) and as rclpy message objects (what a node does).
2. lockstep: every bundled bag through the graph in lockstep (captures/s; capture ->
   /guidance/sectors latency median and p95; targets >= 10 captures/s and < 100 ms).
3. rate: a bag restamped to 15 Hz (a bundled bag's captures looped) replayed at its recorded timing
   with /clock and use_sim_time: captures dropped (target: none) and latency.
The replay subscribes to the topics that time the nodes (small ones where a node publishes one with
its big output) unless --tap-all subscribes to every output, as replay --record does.
For 2 and 3 also each node's latency from its input's arrival to its output (all measured in this
process as receive times of the stamped topics) with the node's own /diagnostics median, and its
CPU share (utime + stime from /proc/<pid>/stat over the run, % of one core), and the input frames
its callbacks took over the graph's life (frames_in of its last /diagnostics): a sensor input that
lost frames in transport shows fewer than were sent.
The machine may be shared with other work: the figures say what it did during this run.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
import math
import os
from pathlib import Path
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.bag_reading import header_stamp_ns, with_header_stamp  # noqa: E402
from guidance_nodes.launcher.bag_source import BagSource  # noqa: E402
from guidance_nodes.launcher.progress import ReplayStats  # noqa: E402
from guidance_nodes.launcher.replay import (  # noqa: E402  (below sys.path.insert)
    ReplayHooks,
    ReplayJob,
    ReplayOptions,
    run_replay,
)
from guidance_nodes.ros_support.dds_isolation import isolate_dds  # noqa: E402
from guidance_nodes.ros_support.transport import ensure_transport_profile  # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's packages, below sys.path.insert)

CLOCK_TICK_S = 1.0 / os.sysconf('SC_CLK_TCK')
# this process: the bag player and the subscriptions that time the outputs
LAUNCHER = '(replay, taps)'
# node -> (its output topic, the topics whose latest arrival is its input; None = the capture
# itself). Small topics stand for big ones published with them (floor_plane publishes its obstacle
# points last, free_space its scan after the grid): the timing taps should not load the graph they
# time. The overlay takes /doors/markers, published right after /doors/poses, which stands for it
# (a MarkerArray has no header of its own to time it by).
NODE_IO = {
    'floor_plane': (topics.OBSTACLE_POINTS, (None,)),
    'floor_expansion': (topics.FLOOR_EXPANDED_MASK, (None, topics.OBSTACLE_POINTS,
                                                     topics.FLOOR_PLANE)),
    'door_detection': (topics.DOOR_POSES, (None, topics.FLOOR_EXPANDED_MASK, topics.FLOOR_PLANE)),
    'free_space': (topics.FREE_SPACE_SCAN, (topics.FLOOR_EXPANDED_MASK, topics.FLOOR_PLANE,
                                            topics.OBSTACLE_POINTS)),
    'guidance': (topics.GUIDANCE_SECTORS, (topics.FREE_SPACE_SCAN,)),
    'overlay': (topics.GUIDANCE_OVERLAY, (None, topics.FLOOR_EXPANDED_MASK,
                                          topics.GUIDANCE_SECTORS,
                                          topics.DOOR_POSES)),
}
TAPPED = tuple(sorted({t for out, ins in NODE_IO.values() for t in (out, *ins) if t}
                      | {topics.DIAGNOSTICS}))


# -- measuring ------------------------------------------------------------------------------------
class TimingSink:
    """
    Receive time of every stamped output and each node's /diagnostics latency.

    The receive times are kept by topic and stamp.
    """

    def __init__(self):
        self.received: dict[str, dict[int, float]] = defaultdict(dict)
        self.diag_latency_ms: dict[str, float] = {}
        # node -> input frames its callbacks took (its /diagnostics)
        self.frames_in: dict[str, int] = {}

    def reset(self) -> None:
        """Start a new bag: its stamps may repeat another bag's."""
        self.received = defaultdict(dict)

    def write(self, topic: str, data: bytes) -> None:
        now = time.perf_counter()
        if topic == topics.DIAGNOSTICS:
            self._diagnostics(data)
        elif topic != topics.GUIDANCE_COMMAND:
            self.received[topic].setdefault(header_stamp_ns(data), now)

    def _diagnostics(self, data: bytes) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.serialization import deserialize_message
        for status in deserialize_message(data, DiagnosticArray).status:
            values = {kv.key: kv.value for kv in status.values}
            try:
                self.diag_latency_ms[status.hardware_id
                                     or status.name] = float(values['latency_ms'])
                self.frames_in[status.hardware_id or status.name] = int(values['frames_in'])
            except (KeyError, ValueError):
                pass


def cpu_seconds(pid: int) -> float | None:
    try:
        fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) * CLOCK_TICK_S   # utime, stime


class CpuMeter:
    """CPU share of each node process between before_bag and after_bag."""

    def __init__(self):
        self.start: dict[str, tuple[int, float, float]] = {}
        self.share: dict[str, float] = {}

    def before(self, supervisor, _source) -> None:
        now = time.monotonic()
        pids = {**supervisor.pids(), LAUNCHER: os.getpid()}
        self.start = {name: (pid, cpu_seconds(pid) or 0.0, now) for name, pid in pids.items()}

    def after(self, supervisor, _stats) -> None:
        now = time.monotonic()
        pids = {**supervisor.pids(), LAUNCHER: os.getpid()}
        for name, (pid, cpu0, t0) in self.start.items():
            cpu1 = cpu_seconds(pid) if pids.get(name) == pid else None
            self.share[name] = math.nan if cpu1 is None else 100.0 * (cpu1
                                                                      - cpu0) / max(now - t0, 1e-9)


def node_latencies(received: dict[str, dict[int, float]],
                   stats: ReplayStats) -> dict[str, tuple[list, list]]:
    """{node: (own latencies s, input published -> output latencies s)} over one bag's captures."""
    sent = stats.sent_s
    out = {}
    for node, (topic, inputs) in NODE_IO.items():
        own, total = [], []
        for stamp, t_out in received.get(topic, {}).items():
            if stamp not in sent:
                continue
            arrivals = [sent[stamp] if i is None else received.get(i,
                                                                   {}).get(stamp) for i in inputs]
            arrivals = [a for a in arrivals if a is not None and a <= t_out]
            if arrivals:
                own.append(t_out - max(arrivals))
            total.append(t_out - sent[stamp])
        out[node] = (own, total)
    return out


def _median_ms(values: list[float]) -> float:
    return 1e3 * float(np.median(values)) if values else math.nan


def print_nodes(sink: TimingSink, latencies: dict[str, tuple[list, list]], cpu: CpuMeter) -> None:
    print(
        f'  {"node":16s} {"own ms":>8s} {"from input ms":>14s} {"diagnostics ms":>15s}'
        f' {"CPU % core":>11s} {"frames in":>10s}')
    for name in sorted(set(cpu.share) | set(latencies)):
        own, total = (_median_ms(v) for v in latencies.get(name, ([], [])))
        diag = next((v for k, v in sink.diag_latency_ms.items() if name in k), math.nan)
        taken = next((str(v) for k, v in sink.frames_in.items() if name in k), '-')
        print(
            f'  {name:16s} {own:8.1f} {total:14.1f} {diag:15.1f}'
            f' {cpu.share.get(name, math.nan):11.1f} {taken:>10s}')
    print(
        f'  {"all processes":16s} {"":8s} {"":14s} {"":15s}'
        f' {float(np.nansum(list(cpu.share.values()))):11.1f}')


def summarise(label: str, stats: list[ReplayStats]) -> None:
    latencies = (
        np.concatenate([np.asarray(s.latencies_s) for s in stats]) * 1e3 if stats else np.array([])
    )
    answered = sum(s.answered for s in stats)
    wall = sum(s.wall_s for s in stats)
    captures = sum(s.captures_in for s in stats)
    dropped = sum(s.dropped for s in stats)
    med = float(np.median(latencies)) if latencies.size else math.nan
    p95 = float(np.percentile(latencies, 95)) if latencies.size else math.nan
    print(
        f'{label}: {captures} captures, {answered} answered, {dropped} dropped,'
        f' {answered / wall if wall else 0:.2f} captures/s; capture -> /guidance/sectors median'
        f' {med:.0f} ms, p95 {p95:.0f} ms')


def run_graph(label: str, jobs: list[ReplayJob], options: ReplayOptions) -> None:
    sink, cpu = TimingSink(), CpuMeter()
    cpu_all: dict[str, list[float]] = defaultdict(list)
    outputs: dict[str, int] = defaultdict(int)    # topic -> captures it answered
    latencies: dict[str, tuple[list, list]] = defaultdict(lambda: ([], []))

    def before(supervisor, source) -> None:
        sink.reset()
        cpu.before(supervisor, source)

    def after(supervisor, stats) -> None:
        cpu.after(supervisor, stats)
        for topic in {t for t, _ in NODE_IO.values()}:
            outputs[topic] += sum(1 for stamp in sink.received.get(topic, {})
                                  if stamp in stats.sent_s)
        for name, share in cpu.share.items():
            cpu_all[name].append(share)
        for name, (own, total) in node_latencies(sink.received, stats).items():
            latencies[name][0].extend(own)
            latencies[name][1].extend(total)

    stats = run_replay(jobs, options, hooks=ReplayHooks(before_bag=before, after_bag=after,
                                                        sink=sink))
    cpu.share = {name: float(np.nanmean(v)) if not all(math.isnan(x) for x in v) else math.nan
                 for name, v in cpu_all.items()}
    summarise(label, stats)
    print('  captures answered per output: ' + ', '.join(f'{t} {n}' for t,
                                                         n in sorted(outputs.items())))
    print_nodes(sink, latencies, cpu)


# -- a 15 Hz bag
# ------------------------------------------------------------------------------------
def restamped_bag(source_bag: Path, out: Path, *, rate_hz: float, captures: int) -> Path:
    """
    Write the source's captures looped to `captures` captures at rate_hz.

    The stamps are rewritten in the CDR.
    """
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore
    typestore = get_typestore(Stores.ROS2_JAZZY)
    source = BagSource(source_bag)
    originals = [c for c in source.captures() if c.has_fisheye]
    writer = Writer(out, version=9)
    writer.open()
    conns = {t: writer.add_connection(t, source.topics[t], typestore=typestore)
             for t in source.input_topics}
    period_ns = int(round(1e9 / rate_hz))
    start_ns = originals[0].stamp_ns
    for k in range(captures):
        capture = originals[k % len(originals)]
        new_stamp = start_ns + k * period_ns
        for msg in capture.messages:
            stamp = new_stamp + (msg.stamp_ns - capture.stamp_ns)
            writer.write(conns[msg.topic], stamp, with_header_stamp(msg.data, stamp))
    writer.close()
    if source.rig_file:
        shutil.copyfile(source.rig_file, out / 'rig.yaml')
    return out


# -- transport
# --------------------------------------------------------------------------------------
def echo_main() -> int:
    """Child process: send every /bench/ping back on /bench/pong (raw and object modes)."""
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import Image
    rclpy.init()
    node = rclpy.create_node('bench_echo')
    qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
    raw_pub = node.create_publisher(Image, '/bench/pong_raw', qos)
    obj_pub = node.create_publisher(Image, '/bench/pong_obj', qos)
    node.create_subscription(Image, '/bench/ping_raw', raw_pub.publish, qos, raw=True)
    node.create_subscription(Image, '/bench/ping_obj', obj_pub.publish, qos)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


def transport(rounds: int) -> None:
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message

    from msg_adapters import array_to_image, image_to_array, make_header
    ensure_transport_profile()   # as every node and the launcher do (the echo child inherits it)
    echo = subprocess.Popen([sys.executable, __file__, '--echo'], start_new_session=True)
    rclpy.init()
    try:
        node = rclpy.create_node('bench_ping')
        qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        from sensor_msgs.msg import Image
        got: list = []
        pubs = {m: node.create_publisher(Image, f'/bench/ping_{m}', qos) for m in ('raw', 'obj')}
        node.create_subscription(Image, '/bench/pong_raw', got.append, qos, raw=True)
        node.create_subscription(Image, '/bench/pong_obj', lambda m: got.append(image_to_array(m)),
                                 qos)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (all(p.get_subscription_count()
                                                       for p in pubs.values())
                                                   and node.count_publishers('/bench/pong_obj')):
            rclpy.spin_once(node, timeout_sec=0.05)
        time.sleep(0.5)
        bgr = np.random.default_rng(0).integers(0, 255, (960, 1280, 3), dtype=np.uint8)
        msg = array_to_image(bgr, 'bgr8', make_header(1, 'fisheye_optical_frame'))
        payloads = {'raw': serialize_message(msg), 'obj': msg}
        print(
            f'transport of a 1280x960 bgr8 image ({bgr.nbytes / 1e6:.1f} MB) to another process'
            f' and back, {rounds} rounds:')
        for mode, label in (('raw', 'serialized bytes (replay)'),
                            ('obj', 'rclpy message objects (nodes)')):
            rtts = []
            for _ in range(rounds):
                got.clear()
                t0 = time.perf_counter()
                pubs[mode].publish(payloads[mode])
                limit = t0 + 3.0
                while not got and time.perf_counter() < limit:
                    rclpy.spin_once(node, timeout_sec=0.005)
                if got:
                    rtts.append(time.perf_counter() - t0)
            if rtts:
                print(
                    f'  {label:32s}: one way median {500 * np.median(rtts):.1f} ms (round trip'
                    f' median {1e3 * np.median(rtts):.1f} ms, p95'
                    f' {1e3 * np.percentile(rtts, 95):.1f} ms)')
            else:
                print(f'  {label:32s}: no answer')
    finally:
        rclpy.shutdown()
        os.killpg(echo.pid, 2)
        echo.wait(5)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--echo', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--bags', type=Path, default=paths.bags_dir())
    parser.add_argument('--captures', type=int, default=None,
                        help='per bag in lockstep (default: all)')
    parser.add_argument('--rate-captures', type=int, default=60,
                        help='captures of the 15 Hz bag (default 60)')
    parser.add_argument('--rounds', type=int, default=40, help='transport rounds (default 40)')
    parser.add_argument('--skip-lockstep', action='store_true')
    parser.add_argument('--skip-rate', action='store_true')
    parser.add_argument('--skip-transport', action='store_true')
    parser.add_argument(
        '--tap-all', action='store_true',
        help='subscribe to every output, as replay --record does (default: the timing topics)')
    args = parser.parse_args()
    if args.echo:
        return echo_main()
    # localhost and a domain id of our own: another graph on this machine must not answer
    isolate_dds()
    print(f'machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at start '
          '(shared with other work: figures are of this run)')
    if not args.skip_transport:
        transport(args.rounds)
    bags = sorted(p.parent for p in args.bags.glob('*/metadata.yaml'))
    if not bags:
        print(f'no bags in {args.bags}')
        return 1
    common = {'tap_outputs': args.tap_all, 'tap_topics': TAPPED, 'record_diagnostics': True,
              'progress': False, 'overrides': ('speech.enabled:=false',),
              'say': lambda _text: None}
    with tempfile.TemporaryDirectory(prefix='bench_graph_') as tmp:
        if not args.skip_lockstep:
            run_graph(f'lockstep over {len(bags)} bags', [ReplayJob(b) for b in bags],
                      ReplayOptions(lockstep=True, max_captures=args.captures,
                                    log_dir=Path(tmp) / 'logs_lockstep',
                                    **common))
        if not args.skip_rate:
            bag = restamped_bag(bags[0], Path(tmp) / 'at_15hz', rate_hz=15.0,
                                captures=args.rate_captures)
            run_graph(
                f'{bags[0].name} looped to {args.rate_captures} captures at 15 Hz, recorded'
                ' timing', [ReplayJob(bag)],
                ReplayOptions(rate=1.0, log_dir=Path(tmp) / 'logs_rate', **common))
    print(f'load average {os.getloadavg()[0]:.1f} at the end')
    return 0


if __name__ == '__main__':
    sys.exit(main())
