"""Door detection over the bundled bags: the node's work per capture (ms, medians) and Table III.

Usage: .venv/bin/python benchmarks/bench_doors.py [--floor truth|pipeline] [--floor-cache DIR]
                                                  [--repeat N] [--threads N] [--profile N] [--reduction R]
                                                  [--pictures DIR] [BAG ...]

Per capture it does what the door_detection node does: take the CDR bytes of the fisheye image
(/fisheye/image_raw/compressed, JPEG 1280x960), the floor mask and the plane as rclpy takes them
off DDS (deserialize), decode them with msg_adapters, run DoorDetector, build the PoseArray and
MarkerArray and serialize them (what publish does). It prints per bag the median CPU ms of the
whole node work, wall ms of each stage, and Hd (doors in hypotheses / doors in view), Dd
(verified / in hypotheses) and false doors per frame, laid out as Table III (over every hypothesis,
and per hypothesis kind: scoring/door_table.py), then the medians over all captures. --floor picks
the upstream inputs: 'truth' = the bag's true floor mask and plane
(/ground_truth/fisheye_floor_mask, /ground_truth/floor_plane), 'pipeline' = floor_plane
on the depth image and floor_expansion on the fisheye (what the graph feeds it; prepared once,
not timed, and kept in --floor-cache so that runs compare on the same inputs). --threads sets
cv2.setNumThreads (the nodes run OpenCV single-threaded: 1). --profile N prints the N hottest
functions (cProfile, cumulative) of the node work. Times: the machine is shared with other
processes, so wall-clock includes waiting for a core; CPU ms counts all of this process's threads.
"""
from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import statistics
import sys
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.doors.detector import DoorDetector  # noqa: E402
from guidance_nodes.doors.picture import draw_view  # noqa: E402
from guidance_nodes.geometry.floor_frame import FloorPlane  # noqa: E402
from guidance_nodes.rig import Rig  # noqa: E402
from guidance_nodes.scoring.door_captures import Capture, bag_rig, read_captures  # noqa: E402
from guidance_nodes.scoring.door_table import HYPOTHESIS_KINDS, kind_scores  # noqa: E402
from guidance_nodes.scoring.doors import DoorScore, score_frame, total  # noqa: E402


class DoorNodeWork:
    """What the door_detection node does per capture, stage by stage (see its _on_* and _answer)."""

    def __init__(self, *, reduction: int = 2) -> None:
        from geometry_msgs.msg import TransformStamped
        from sensor_msgs.msg import Image
        self.detector = DoorDetector()
        self.reduction = reduction
        self._types = (Image, TransformStamped)

    def run(self, capture: Capture, rig: Rig, stages: dict[str, float]):
        from rclpy.serialization import deserialize_message, serialize_message
        from guidance_nodes.nodes.door_detection_node import door_markers
        from msg_adapters import colour_image_to_bgr, image_to_array, make_header, poses_to_pose_array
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


STAGE_ORDER = ('receive', 'mask+plane', 'decode', 'view', 'lines', 'hypotheses', 'verify', 'detect',
               'messages', 'publish')


def bench_bag(bag: Path, *, floor: str, floor_cache: Path | None, repeat: int, pictures: Path | None,
              profiler: cProfile.Profile | None, reduction: int = 2
              ) -> tuple[DoorScore, dict[str, DoorScore], list[float], list[float], list[dict]]:
    rig = bag_rig(bag)
    captures = read_captures(bag, rig, floor=floor, floor_cache=floor_cache)
    work = DoorNodeWork(reduction=reduction)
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
        kinds.append(kind_scores(capture.truth, result))
        if pictures is not None and result is not None and result.view_bgr is not None:
            cv2.imwrite(str(pictures / f'{bag.name}_{k:03d}.png'), draw_view(result))
    return total(scores), {k: total(f[k] for f in kinds) for k in HYPOTHESIS_KINDS}, cpu_ms, wall_ms, stage_rows


def stage_medians(rows: list[dict]) -> dict[str, float]:
    """Median ms of each stage over the captures (a stage a capture skipped counts as 0)."""
    names = [n for n in STAGE_ORDER if any(n in r for r in rows)]
    names += sorted({n for r in rows for n in r} - set(names))
    return {n: statistics.median(r.get(n, 0.0) for r in rows) for n in names}


def _pct(x: float) -> str:
    return '   -  ' if math.isnan(x) else f'{100 * x:6.1f}'


def _sum_scores(scores: list[DoorScore]) -> DoorScore:
    return DoorScore(frames=sum(x.frames for x in scores), in_view=sum(x.in_view for x in scores),
                     in_hypotheses=sum(x.in_hypotheses for x in scores),
                     verified=sum(x.verified for x in scores), detections=sum(x.detections for x in scores),
                     false_doors=sum(x.false_doors for x in scores))


def machine_load() -> str:
    try:
        return 'load average ' + ' '.join(Path('/proc/loadavg').read_text().split()[:3])
    except OSError:
        return 'load average unknown'


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bags', nargs='*', type=Path, help='bag folders (default: every bundled bag)')
    parser.add_argument('--floor', choices=('truth', 'pipeline'), default='truth')
    parser.add_argument('--floor-cache', type=Path, default=None,
                        help='keep / reuse the pipeline floor here (DIR/<bag>.npz)')
    parser.add_argument('--repeat', type=int, default=3, help='node runs per capture for timing')
    parser.add_argument('--threads', type=int, default=1, help='cv2.setNumThreads (nodes: 1)')
    parser.add_argument('--profile', type=int, default=0, help='print the N hottest functions')
    parser.add_argument('--pictures', type=Path, default=None, help='write the vertical views here')
    parser.add_argument('--reduction', type=int, default=2, choices=(1, 2, 4),
                        help='JPEG decoded reduced by this (the node\'s image_reduction)')
    args = parser.parse_args(argv)
    bags = args.bags or sorted(p for p in paths.bags_dir().iterdir() if (p / 'metadata.yaml').is_file())
    if not bags:
        print(f'no bags in {paths.bags_dir()}', file=sys.stderr)
        return 1
    if args.pictures:
        args.pictures.mkdir(parents=True, exist_ok=True)
    cv2.setNumThreads(args.threads)
    profiler = cProfile.Profile() if args.profile else None
    print(f'door_detection node work per capture, floor inputs: {args.floor}; {args.repeat} runs per capture; '
          f'image reduction {args.reduction}; cv2 threads {cv2.getNumThreads()}; '
          f'shared machine ({machine_load()} at start)')
    print(f'{"case":26s} {"frames":>6s} {"cpu ms":>6s} {"wall ms":>7s} {"Hd %":>6s} {"Dd %":>6s} '
          f'{"false/frame":>11s} {"in view":>7s} {"in hyp":>6s} {"verif":>5s}  '
          'Hd/Dd % per kind; stages (median wall ms)')
    scores, all_cpu, all_wall, all_stages = [], [], [], []
    for bag in bags:
        score, by_kind, cpu_ms, wall_ms, stages = bench_bag(bag, floor=args.floor, floor_cache=args.floor_cache,
                                                   repeat=args.repeat, pictures=args.pictures, profiler=profiler,
                                                   reduction=args.reduction)
        scores.append(score)
        all_cpu += cpu_ms
        all_wall += wall_ms
        all_stages += stages
        text = ' '.join(f'{k} {_pct(v.hd).strip()}/{_pct(v.dd).strip()}' for k, v in by_kind.items()) + '; ' + \
            ' '.join(f'{k} {v:.1f}' for k, v in stage_medians(stages).items())
        print(f'{bag.name:26s} {score.frames:6d} {statistics.median(cpu_ms):6.1f} {statistics.median(wall_ms):7.1f} '
              f'{_pct(score.hd)} {_pct(score.dd)} {score.false_per_frame:11.3f} {score.in_view:7d} '
              f'{score.in_hypotheses:6d} {score.verified:5d}  {text}')
    s = _sum_scores(scores)
    print(f'{"Sigma (all captures)":26s} {s.frames:6d} {statistics.median(all_cpu):6.1f} '
          f'{statistics.median(all_wall):7.1f} {_pct(s.hd)} {_pct(s.dd)} {s.false_per_frame:11.3f} '
          f'{s.in_view:7d} {s.in_hypotheses:6d} {s.verified:5d}  (false doors: {s.false_doors})')
    print('stage medians over all captures (wall ms): '
          + ' '.join(f'{k} {v:.2f}' for k, v in stage_medians(all_stages).items()))
    print(f'bags with false doors: {[b.name for b, x in zip(bags, scores) if x.false_doors] or "none"}; '
          f'{machine_load()} at end')
    print('(Table III of the paper, Two-line: 0.86-3.02 s per frame, Hd 56.67 %, Dd 86.67 %)')
    if profiler:
        pstats.Stats(profiler).sort_stats('cumulative').print_stats(args.profile)
    return 0


if __name__ == '__main__':
    sys.exit(main())
