# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Door detection over the bundled bags: the node's work per capture (ms, medians) and Table III.

Usage: .venv/bin/python benchmarks/bench_doors.py [--floor truth|pipeline] [--floor-cache DIR]
           [--repeat N] [--threads N] [--profile N] [--reduction R] [--pictures DIR] [BAG ...]

Per capture it does what the door_detection node does: take the CDR bytes of the fisheye image
(/fisheye/image_raw/compressed, JPEG 1280x960), the floor mask and the plane as rclpy takes them
off DDS (deserialize), decode them with msg_adapters, run DoorDetector, build the PoseArray and
MarkerArray and serialize them (what publish does). It prints per bag, laid out as Table III,
the median CPU ms of the whole node work, and for each hypothesis kind (Two-line, One-line) its
median wall ms, Hd (doors in its hypotheses / doors in view) and Dd (doors it verified / doors in
its hypotheses; scoring/door_table.py's kind_scores); then the doors found over the doors in view
(a door counts per capture), the false doors and the median wall ms of each stage; then the same
over all captures. --floor picks the upstream inputs: 'truth' = the bag's true floor mask and
plane (/ground_truth/fisheye_floor_mask, /ground_truth/floor_plane), 'pipeline' = floor_plane
on the depth image and floor_expansion on the fisheye (what the graph feeds it; prepared once,
not timed, and kept in --floor-cache so that runs compare on the same inputs). --threads sets
cv2.setNumThreads (the nodes run OpenCV single-threaded: 1). --profile N prints the N hottest
functions (cProfile, cumulative) of the node work. Times: the machine is shared with other
processes, so wall-clock includes waiting for a core; CPU ms counts all of this process's threads.
"""

from __future__ import annotations

import argparse
import cProfile
from dataclasses import dataclass
import math
from pathlib import Path
import pstats
import statistics
import sys
import time

import cv2

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.doors.detector import DoorDetector, ONE_LINE, TWO_LINE  # noqa: E402
from guidance_nodes.doors.options import DoorOptions  # noqa: E402
from guidance_nodes.doors.picture import draw_view  # noqa: E402
from guidance_nodes.geometry.floor_frame import FloorPlane  # noqa: E402
from guidance_nodes.options import with_values  # noqa: E402
from guidance_nodes.rig import Rig  # noqa: E402
from guidance_nodes.scoring.door_captures import bag_rig, Capture, read_captures  # noqa: E402
from guidance_nodes.scoring.door_table import HYPOTHESIS_KINDS, kind_scores  # noqa: E402
from guidance_nodes.scoring.doors import DoorScore, pool, score_frame, total  # noqa: E402


class DoorNodeWork:
    """What the door_detection node does per capture, by stage (see its _on_* and _answer)."""

    def __init__(self, *, reduction: int = 2, options: DoorOptions = DoorOptions()) -> None:
        from geometry_msgs.msg import TransformStamped
        from sensor_msgs.msg import Image
        self.detector = DoorDetector(options=options)
        self.reduction = reduction
        self._types = (Image, TransformStamped)

    def run(self, capture: Capture, rig: Rig, stages: dict[str, float]):
        from rclpy.serialization import deserialize_message, serialize_message
        from guidance_nodes.nodes.door_detection_node import door_markers
        from msg_adapters import (
            colour_image_to_bgr, image_to_array, make_header, poses_to_pose_array,)
        from guidance_nodes.plane_message import transform_to_floor_plane
        image_cls, plane_cls = self._types
        t = time.perf_counter()
        image_msg = deserialize_message(*capture.image)
        mask_msg = deserialize_message(capture.mask, image_cls)
        plane_msg = deserialize_message(capture.plane, plane_cls) if capture.plane else None
        t = lap_ms(stages, 'receive', t)
        plane: FloorPlane | None = transform_to_floor_plane(plane_msg) if plane_msg else None
        mask = image_to_array(mask_msg)
        has_floor = bool(mask.any())
        t = lap_ms(stages, 'mask+plane', t)
        result = None
        if has_floor:
            bgr = colour_image_to_bgr(image_msg, reduction=self.reduction)
            t = lap_ms(stages, 'decode', t)
            result = self.detector.detect(bgr, mask, plane, rig)
            for name, ms in result.timings_ms.items():
                if name != 'total':
                    stages[name] = stages.get(name, 0.0) + ms
            t = lap_ms(stages, 'detect', t)
        doors = result.doors if result else []
        header = make_header(capture.stamp_ns, topics.FOOTPRINT_FRAME)
        poses = poses_to_pose_array([d.pose_matrix() for d in doors], header)
        markers = door_markers(doors, header, poses=poses.poses)
        t = lap_ms(stages, 'messages', t)
        serialize_message(poses), serialize_message(markers)
        lap_ms(stages, 'publish', t)
        return result


def lap_ms(stages: dict[str, float], name: str, t0: float) -> float:
    now = time.perf_counter()
    stages[name] = stages.get(name, 0.0) + (now - t0) * 1e3
    return now


STAGE_ORDER = ('receive', 'mask+plane', 'decode', 'view', 'wall_foot', 'lines', 'hypotheses',
               'verify', 'one_line',
               'detect', 'messages', 'publish')
KINDS = HYPOTHESIS_KINDS   # (TWO_LINE, ONE_LINE)
# the stages of each kind's time
KIND_STAGES = {TWO_LINE: ('hypotheses', 'verify'), ONE_LINE: ('one_line',)}


@dataclass
class BagBench:
    """One bag's door scores (all doors, and per hypothesis kind) and its timings."""

    score: DoorScore
    kinds: dict[str, DoorScore]      # TWO_LINE / ONE_LINE: Hd and Dd within that kind
    cpu_ms: list[float]
    wall_ms: list[float]
    stages: list[dict]

    def __iter__(self):   # (score, cpu_ms, wall_ms, stages), as callers unpack it
        return iter((self.score, self.cpu_ms, self.wall_ms, self.stages))


def bench_bag(bag: Path, *, floor: str, floor_cache: Path | None, repeat: int, pictures: Path
              | None,
              profiler: cProfile.Profile | None, reduction: int = 2,
              options: DoorOptions = DoorOptions()
              ) -> BagBench:
    rig = bag_rig(bag)
    captures = read_captures(bag, rig, floor=floor, floor_cache=floor_cache)
    work = DoorNodeWork(reduction=reduction, options=options)
    scores, kinds, cpu_ms, wall_ms, stage_rows = [], [], [], [], []
    for k, capture in enumerate(captures):
        for _ in range(repeat):
            stages: dict[str, float] = {}
            if profiler:
                profiler.enable()
            t0, c0 = time.perf_counter(), time.process_time()
            result = work.run(capture, rig, stages)
            wall_ms.append((time.perf_counter() - t0) * 1e3)
            cpu_ms.append((time.process_time() - c0) * 1e3)
            if profiler:
                profiler.disable()
            stage_rows.append(stages)
        candidates = result.candidates if result else []
        doors = result.doors if result else []
        scores.append(score_frame(capture.truth, [d.pose_matrix() for d in candidates],
                                  [d.pose_matrix() for d in doors]))
        # each kind on its own: its hypotheses, its doors
        kinds.append(kind_scores(capture.truth, result))
        if pictures is not None and result is not None and result.view_bgr is not None:
            cv2.imwrite(str(pictures / f'{bag.name}_{k:03d}.png'), draw_view(result))
    return BagBench(total(scores), {k: total(f[k] for f in kinds) for k in KINDS}, cpu_ms, wall_ms,
                    stage_rows)


def stage_medians(rows: list[dict]) -> dict[str, float]:
    """Median ms of each stage over the captures (a stage a capture skipped counts as 0)."""
    names = [n for n in STAGE_ORDER if any(n in r for r in rows)]
    names += sorted({n for r in rows for n in r} - set(names))
    return {n: statistics.median(r.get(n, 0.0) for r in rows) for n in names}


def _pct(x: float) -> str:
    return '   -  ' if math.isnan(x) else f'{100 * x:6.1f}'


def _kind_ms(stages: list[dict], kind: str) -> float:
    """Median wall ms of a hypothesis kind's stages over the captures."""
    return statistics.median(sum(r.get(n, 0.0) for n in KIND_STAGES[kind])
                             for r in stages) if stages else math.nan


def _row(name: str, score: DoorScore, kinds: dict[str, DoorScore], cpu_ms: list[float],
         wall_ms: list[float],
         stages: list[dict]) -> str:
    """
    One line of the table.

    Times, Hd and Dd of each kind, doors found over doors in view, false doors.
    """
    cells = ' | '.join(f'{_kind_ms(stages, k):5.1f} {_pct(kinds[k].hd)} {_pct(kinds[k].dd)}'
                       for k in KINDS)
    found = f'{score.verified} / {score.in_view}' + (
        f' ({100 * score.verified / score.in_view:3.0f} %)' if score.in_view else '       '
    )
    return (
        f'{name:26s} {score.frames:6d} {statistics.median(cpu_ms):6.1f}'
        f' {statistics.median(wall_ms):7.1f} | {cells} | {found:>17s} {score.false_doors:5d}')


def _value(text: str):
    """
    Parse an option value from the command line.

    A number, a boolean, a tuple of numbers or the text.
    """
    import ast
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text
    return tuple(value) if isinstance(value, list) else value


def machine_load() -> str:
    try:
        return 'load average ' + ' '.join(Path('/proc/loadavg').read_text().split()[:3])
    except OSError:
        return 'load average unknown'


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('bags', nargs='*', type=Path,
                        help='bag folders (default: every bundled bag)')
    parser.add_argument('--floor', choices=('truth', 'pipeline'), default='truth')
    parser.add_argument('--floor-cache', type=Path, default=None,
                        help='keep / reuse the pipeline floor here (DIR/<bag>.npz)')
    parser.add_argument('--repeat', type=int, default=3, help='node runs per capture for timing')
    parser.add_argument('--threads', type=int, default=1, help='cv2.setNumThreads (nodes: 1)')
    parser.add_argument('--profile', type=int, default=0, help='print the N hottest functions')
    parser.add_argument('--profile-sort', default='cumulative', choices=('cumulative', 'tottime'),
                        help='order of the profile')
    parser.add_argument('--pictures', type=Path, default=None,
                        help='write the vertical views here')
    parser.add_argument('--reduction', type=int, default=2, choices=(1, 2, 4),
                        help="JPEG decoded reduced by this (the node's image_reduction)")
    parser.add_argument(
        '--set',
        action='append',
        default=[],
        metavar='PATH=VALUE',
        help=(
            "a detector option changed (e.g. hypotheses.width_max_m=1.6), as the node's parameter"
        ),
    )
    args = parser.parse_args(argv)
    options = with_values(DoorOptions(), {k: _value(v) for k, v in (item.split('=', 1)
                                                                    for item in args.set)})
    bags = args.bags or sorted(p for p in paths.bags_dir().iterdir()
                               if (p / 'metadata.yaml').is_file())
    if not bags:
        print(f'no bags in {paths.bags_dir()}', file=sys.stderr)
        return 1
    if args.pictures:
        args.pictures.mkdir(parents=True, exist_ok=True)
    cv2.setNumThreads(args.threads)
    profiler = cProfile.Profile() if args.profile else None
    print(
        f'door_detection node work per capture, floor inputs: {args.floor}; {args.repeat} runs per'
        f' capture; image reduction {args.reduction}; cv2 threads {cv2.getNumThreads()}; shared'
        f' machine ({machine_load()} at start)')
    print(f'{"":26s} {"":6s} {"":6s} {"":7s} |  Two-line hypotheses |  One-line hypotheses |')
    print(
        f'{"case":26s} {"frames":>6s} {"cpu ms":>6s} {"wall ms":>7s} | {"ms":>5s} {"Hd %":>6s}'
        f' {"Dd %":>6s} | {"ms":>5s} {"Hd %":>6s} {"Dd %":>6s} | {"found / in view":>17s}'
        f' {"false":>5s}  stages (median wall ms)')
    benches = []
    for bag in bags:
        b = bench_bag(bag, floor=args.floor, floor_cache=args.floor_cache, repeat=args.repeat,
                      pictures=args.pictures,
                      profiler=profiler, reduction=args.reduction, options=options)
        benches.append(b)
        print(_row(bag.name, b.score, b.kinds, b.cpu_ms, b.wall_ms, b.stages)
              + '  ' + ' '.join(f'{k} {v:.1f}' for k, v in stage_medians(b.stages).items()))
    s = pool([b.score for b in benches])
    kinds = {k: pool([b.kinds[k] for b in benches]) for k in KINDS}
    every = lambda name: [x for b in benches for x in getattr(b, name)]   # noqa: E731
    print(_row('Sigma (all captures)', s, kinds, every('cpu_ms'), every('wall_ms'),
               every('stages')))
    print('stage medians over all captures (wall ms): '
          + ' '.join(f'{k} {v:.2f}' for k, v in stage_medians(every('stages')).items()))
    print(
        'bags with false doors:'
        f' {[b.name for b, x in zip(bags, benches) if x.score.false_doors] or "none"};'
        f' {machine_load()} at end')
    print('(Table III of the paper, Sigma: Two-line 2.07 s per frame, Hd 56.67 %, Dd 86.67 %; '
          'One-line 6.90 s, Hd 95 %, Dd 45 %)')
    if profiler:
        pstats.Stats(profiler).sort_stats(args.profile_sort).print_stats(args.profile)
    return 0


if __name__ == '__main__':
    sys.exit(main())
