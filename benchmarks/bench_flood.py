#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
A flood at 5x the camera rate.

Latency of what is answered and peak memory of every node (issue 16, point 4).

    .venv/bin/python benchmarks/bench_flood.py [--bag bags/indoor1_natural] [--raw] [--rate-hz 15]
        [--factor 5] [--before-s 20] [--flood-s 25] [--after-s 15]

The processing graph runs as `guidance-launch live` runs it (drivers skipped) and a publisher of
our own sends a bag's captures, restamped with wall-clock time, as synchronised depth + fisheye
pairs: --before-s at the camera rate, --flood-s at factor x that rate, --after-s at the camera
rate again. --raw sends the fisheye as bgr8 Image (3.7 MB a frame) instead of the bag's JPEG.
Printed per phase: captures sent and answered by /guidance/sectors, latency (publish -> sectors)
median / p95 / max, answers with floor; per node: peak RSS (VmHWM) after the camera-rate phase
and after the flood, and their ratio (target <= 1.5); floor_expansion's dropped_overload and the
warnings each node logged.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
from pathlib import Path
import statistics
import sys
import tempfile
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes.ros_support.dds_isolation import isolate_dds  # noqa: E402

isolate_dds()   # before rclpy and before the nodes start: this graph is ours alone

import numpy as np  # noqa: E402

from guidance_nodes import paths, topics  # noqa: E402, I100  (isolate_dds() runs first)
from guidance_nodes.launcher.bag_source import BagSource  # noqa: E402
from guidance_nodes.launcher.graph_probe import GraphProbe  # noqa: E402


@dataclass
class Phase:
    name: str
    rate_hz: float
    sent: dict[int, float] = field(default_factory=dict)   # stamp -> perf_counter at publish
    # node -> CPU seconds used during the phase
    cpu_s: dict[str, float] = field(default_factory=dict)
    wall_s: float = 0.0


def cpu_seconds(pids: dict[str, int]) -> dict[str, float]:
    """Return utime + stime of each process so far (/proc/<pid>/stat)."""
    import os
    tick = os.sysconf('SC_CLK_TCK')
    out = {}
    for name, pid in pids.items():
        try:
            fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue
        out[name] = (int(fields[11]) + int(fields[12])) / tick
    return out


def raw_captures(captures: list) -> list:
    """Return the captures, the fisheye JPEG replaced by a bgr8 Image (what a raw camera sends)."""
    from dataclasses import replace
    from rclpy.serialization import serialize_message
    from guidance_nodes.bag_reading import BagMessage, deserialise_cdr
    from msg_adapters import array_to_image, colour_image_to_bgr, make_header
    out = []
    for capture in captures:
        messages = []
        for m in capture.messages:
            if m.topic == topics.FISHEYE_COMPRESSED:
                compressed = deserialise_cdr(m.data, m.msgtype)
                image = array_to_image(np.array(colour_image_to_bgr(compressed)), 'bgr8',
                                       make_header(m.stamp_ns, compressed.header.frame_id))
                m = BagMessage(topics.FISHEYE_IMAGE, 'sensor_msgs/msg/Image', m.stamp_ns,
                               serialize_message(image))
            messages.append(m)
        out.append(replace(capture, messages=messages))
    return out


def play(probe: GraphProbe, captures: list, phase: Phase, seconds: float) -> None:
    """Publish captures in a loop at phase.rate_hz for `seconds`, stamped with wall-clock time."""
    import os
    period_s = 1.0 / phase.rate_hz
    pids = {**probe.pids(), '(our publisher)': os.getpid()}
    cpu_before = cpu_seconds(pids)
    start = time.perf_counter()
    k = 0
    while (now := time.perf_counter()) - start < seconds:
        due = start + k * period_s
        if now < due:
            time.sleep(due - now)
        stamp = time.time_ns()
        phase.sent[stamp] = time.perf_counter()
        probe.publish_capture(captures[k % len(captures)], stamp)
        k += 1
    phase.wall_s = time.perf_counter() - start
    cpu_after = cpu_seconds(pids)
    phase.cpu_s = {name: cpu_after[name] - cpu_before[name] for name in cpu_after
                   if name in cpu_before}


# a sector further than this: the answer saw floor (a 'no floor' answer is 0 in every sector)
FLOOR_SEEN_M = 0.0


def report(probe: GraphProbe, phase: Phase) -> None:
    probe.fresh_diagnostics(timeout_s=2.0)
    own = {name: values.get('latency_ms') for name, values in probe.values().items()}
    probe.wait_for(lambda: False, 2.0)   # the last answers come in
    latencies = [1e3 * (probe.sector_times[s] - t) for s,
                 t in phase.sent.items() if s in probe.sector_times]
    with_floor = sum(max(probe.sector_ranges[s]) > FLOOR_SEEN_M for s in phase.sent
                     if s in probe.sector_ranges)
    line = (
        f'{phase.name:>22}: {len(phase.sent)} sent at {phase.rate_hz:.0f} Hz, {len(latencies)}'
        ' answered')
    if latencies:
        line += (
            f', latency median {statistics.median(latencies):.0f} ms, p95'
            f' {np.percentile(latencies, 95):.0f} ms, max {max(latencies):.0f} ms; {with_floor}'
            ' with floor')
    print(line, flush=True)
    print(' ' * 24 + 'each node, arrival -> output (median of its last 100, ms): '
          + ', '.join(f'{name} {ms}' for name, ms in sorted(own.items())), flush=True)
    print(' ' * 24 + 'CPU, % of one core: '
          + ', '.join(f'{name} {100 * cpu / phase.wall_s:.0f}'
                      for name, cpu in sorted(phase.cpu_s.items())), flush=True)
    values = probe.values()
    keys = ('answered', 'answered_after_wait', 'dropped_overload', 'dropped_overflow',
            'last_result', 'last_grid',
            'plane_status')
    for name in ('floor_plane', 'floor_expansion', 'free_space'):
        print(' ' * 24 + f'{name}: ' + ', '.join(f'{k} {values.get(name, {}).get(k)}' for k in keys
                                                 if k in values.get(name, {})), flush=True)


def warnings_logged(log_dir: Path) -> dict[str, int]:
    return {log.stem: sum('WARN' in line for line in log.read_text(errors='replace').splitlines())
            for log in sorted(log_dir.glob('*.log'))}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--bag', type=Path, default=paths.bags_dir() / 'indoor1_natural')
    parser.add_argument('--raw', action='store_true', help='fisheye as bgr8 Image instead of JPEG')
    parser.add_argument('--rate-hz', type=float, default=15.0)
    parser.add_argument('--factor', type=float, default=5.0)
    parser.add_argument('--before-s', type=float, default=20.0)
    parser.add_argument('--flood-s', type=float, default=25.0)
    parser.add_argument('--after-s', type=float, default=15.0)
    parser.add_argument(
        '--param', action='append', default=[], metavar='NODE.NAME:=VALUE',
        help='override a node parameter (repeatable), e.g. floor_expansion.max_queued_frames:=1')
    args = parser.parse_args()
    source = BagSource(args.bag)
    captures = [c for c in source.captures() if c.has_fisheye]
    if args.raw:
        captures = raw_captures(captures)
    log_dir = Path(tempfile.mkdtemp(prefix='bench_flood_'))
    print(
        f'{args.bag.name}: {len(captures)} captures, fisheye {"bgr8" if args.raw else "JPEG"};'
        f' node logs {log_dir}')
    with GraphProbe(source.rig_file or paths.default_rig_file(), log_dir=log_dir,
                    overrides=args.param) as probe:
        probe.wait_ready()
        stamp = time.time_ns()
        while probe.sectors(stamp, timeout_s=0.1) is None:      # the graph answers: warmed up
            stamp = time.time_ns()
            probe.publish_capture(captures[0], stamp)
            probe.wait_for(lambda: stamp in probe.sector_ranges, 2.0)
        phases = [Phase('at the camera rate', args.rate_hz), Phase(f'flood x{args.factor:g}',
                                                                   args.rate_hz * args.factor),
                  Phase('after the flood', args.rate_hz)]
        play(probe, captures, phases[0], args.before_s)
        report(probe, phases[0])
        base_rss, base_warnings = probe.peak_rss_mb(), warnings_logged(log_dir)
        play(probe, captures, phases[1], args.flood_s)
        report(probe, phases[1])
        flood_rss = probe.peak_rss_mb()
        play(probe, captures, phases[2], args.after_s)
        report(probe, phases[2])
        end_rss, warnings = probe.peak_rss_mb(), warnings_logged(log_dir)
        probe.fresh_diagnostics(timeout_s=3.0)
        values = probe.values()
        print(
            f'{"node":>16} {"peak RSS MB: rate":>18} {"flood":>7} {"ratio":>6} {"now":>7} '
            ' warnings logged (flood+after)')
        now = probe.rss_mb()
        for name in sorted(base_rss):
            ratio = max(flood_rss.get(name, 0.0), end_rss.get(name, 0.0)) / base_rss[name]
            print(
                f'{name:>16} {base_rss[name]:18.0f} {flood_rss.get(name, float("nan")):7.0f}'
                f' {ratio:6.2f} {now.get(name, float("nan")):7.0f} '
                f' {warnings.get(name, 0) - base_warnings.get(name, 0)}')
        expansion = values.get('floor_expansion', {})
        print(
            f'floor_expansion dropped_overload {expansion.get("dropped_overload")},'
            f' dropped_overflow {expansion.get("dropped_overflow")}; restarts'
            f' {probe.supervisor.restarts}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
