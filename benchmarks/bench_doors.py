"""Door detection over the bundled door bags: ms per frame (medians) and the paper's Table III.

Usage: .venv/bin/python benchmarks/bench_doors.py [--floor truth|pipeline] [--repeat N]
                                                  [--pictures DIR] [BAG ...]

Per bag (case) it prints the median time per 1280x960 frame and per stage, and Hd (doors in
hypotheses / doors in view), Dd (verified / in hypotheses) and false doors per frame, laid out
as Table III (Two-line hypotheses; One-line hypotheses are not used: they could not be kept
free of false doors). --floor picks the upstream inputs: 'truth' = the bag's true floor mask
and plane (door detection alone), 'pipeline' = floor_plane on the depth image and
floor_expansion on the fisheye (what the graph feeds it; slower to prepare, not timed).
Times are wall-clock (ms/frame) and this process's CPU time (cpu ms, all its threads) per
frame, medians; the machine is shared, so wall-clock includes waiting for a core.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.door_detection import DoorDetector, draw_view  # noqa: E402
from guidance_nodes.floor_frame import FloorPlane, plane_from_footprint  # noqa: E402
from guidance_nodes.rig import Rig, load_rig  # noqa: E402
from guidance_nodes.scoring.doors import DoorScore, read_truth_doors, score_frame, total  # noqa: E402

TRUTH_PLANE = '/ground_truth/floor_plane'


@dataclass
class Frame:
    stamp_ns: int
    bgr: np.ndarray
    floor_mask: np.ndarray       # uint8, 255 = floor (truth or expanded)
    plane: FloorPlane | None     # depth frame
    truth: list[np.ndarray]      # true door poses in view


def _messages(bag: Path, wanted: set[str]):
    from rosbags.highlevel import AnyReader
    from msg_adapters import stamp_to_ns
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic in wanted]
        for conn, _t, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            yield conn.topic, stamp_to_ns(msg.header.stamp), msg


def read_frames(bag: Path, rig: Rig, *, floor: str) -> list[Frame]:
    """The bag's fisheye frames with a floor mask and plane from the truth or the pipeline."""
    from msg_adapters import colour_image_to_bgr, depth_to_metres, image_to_array, transform_to_matrix
    images, masks, planes, depths = {}, {}, {}, {}
    wanted = {topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED, topics.TRUTH_FLOOR_MASK, TRUTH_PLANE,
              topics.DEPTH_IMAGE}
    for topic, stamp, msg in _messages(bag, wanted):
        if topic in (topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED):
            images[stamp] = np.array(colour_image_to_bgr(msg))
        elif topic == topics.TRUTH_FLOOR_MASK:
            masks[stamp] = np.array(image_to_array(msg))
        elif topic == TRUTH_PLANE:
            planes[stamp] = plane_from_footprint(transform_to_matrix(msg))
        elif floor == 'pipeline':
            depths[stamp] = depth_to_metres(msg, rig.depth.depth_scale)
    truth = read_truth_doors(bag)
    if floor == 'pipeline':
        masks, planes = _pipeline_floor(images, depths, rig)
    frames = []
    for stamp, bgr in sorted(images.items()):
        plane = _nearest(planes, stamp)
        mask = masks.get(stamp)
        if mask is None:
            mask = np.zeros(bgr.shape[:2], np.uint8)
        frames.append(Frame(stamp, bgr, mask, plane, truth.get(stamp, [])))
    return frames


def _nearest(by_stamp: dict, stamp: int, tolerance_ns: int = 40_000_000):
    if not by_stamp:
        return None
    best = min(by_stamp, key=lambda s: abs(s - stamp))
    return by_stamp[best] if abs(best - stamp) <= tolerance_ns else None


def _pipeline_floor(images: dict, depths: dict, rig: Rig) -> tuple[dict, dict]:
    """floor_plane + floor_expansion offline: expanded masks by fisheye stamp, planes by depth stamp."""
    from guidance_nodes.camera_models import depth_model
    from guidance_nodes.floor_expansion import FloorExpander
    from guidance_nodes.floor_plane import classify_depth, find_floor
    model = depth_model(rig.depth)
    expander = FloorExpander(rig)
    planes, depth_masks, obstacles = {}, {}, {}
    for stamp, depth_m in depths.items():
        plane, _reason = find_floor(depth_m, model)
        if plane is not None:
            planes[stamp] = plane
            depth_masks[stamp], _points, obstacles[stamp] = classify_depth(depth_m, model, plane)
    masks = {}
    for stamp, bgr in images.items():
        plane, depth_mask = _nearest(planes, stamp), _nearest(depth_masks, stamp)
        result = expander.expand(bgr, plane, depth_mask, obstacle_points=_nearest(obstacles, stamp))
        masks[stamp] = result.mask.view(np.uint8) * np.uint8(255)
    return masks, planes


def bench_bag(bag: Path, *, floor: str, repeat: int, pictures: Path | None) -> tuple[DoorScore, dict]:
    rig = load_rig(bag / 'rig.yaml') if (bag / 'rig.yaml').is_file() else load_rig(paths.default_rig_file())
    frames = read_frames(bag, rig, floor=floor)
    detector = DoorDetector()
    scores, times, cpu_times, stages = [], [], [], {}
    for k, f in enumerate(frames):
        for _ in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            result = detector.detect(f.bgr, f.floor_mask, f.plane, rig)
            times.append((time.perf_counter() - t0) * 1e3)
            cpu_times.append((time.process_time() - c0) * 1e3)
            for name, ms in result.timings_ms.items():
                stages.setdefault(name, []).append(ms)
        scores.append(score_frame(f.truth, [d.pose_matrix() for d in result.candidates],
                                  [d.pose_matrix() for d in result.doors]))
        if pictures is not None and result.view_bgr is not None:
            cv2.imwrite(str(pictures / f'{bag.name}_{k:03d}.png'), draw_view(result))
    timing = {'median_ms': statistics.median(times) if times else math.nan,
              'cpu_ms': statistics.median(cpu_times) if cpu_times else math.nan,
              **{name: statistics.median(v) for name, v in stages.items()}}
    return total(scores), timing


def _pct(x: float) -> str:
    return '   -  ' if math.isnan(x) else f'{100 * x:6.1f}'


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bags', nargs='*', type=Path, help='bag folders (default: bags/door*)')
    parser.add_argument('--floor', choices=('truth', 'pipeline'), default='truth')
    parser.add_argument('--repeat', type=int, default=3, help='detections per frame for timing')
    parser.add_argument('--pictures', type=Path, default=None, help='write the vertical views here')
    args = parser.parse_args(argv)
    bags = args.bags or sorted(p for p in paths.bags_dir().glob('door*') if p.is_dir())
    if not bags:
        print(f'no door bags in {paths.bags_dir()}', file=sys.stderr)
        return 1
    if args.pictures:
        args.pictures.mkdir(parents=True, exist_ok=True)
    print(f'door detection, floor inputs: {args.floor}; {args.repeat} runs per frame; '
          'shared machine (other processes running)')
    print(f'{"case":28s} {"frames":>6s} {"ms/frame":>8s} {"cpu ms":>6s} {"Hd %":>6s} {"Dd %":>6s} '
          f'{"false/frame":>11s} {"doors in view":>13s}  stages (median wall ms)')
    all_scores, all_times, all_cpu = [], [], []
    for bag in bags:
        score, timing = bench_bag(bag, floor=args.floor, repeat=args.repeat, pictures=args.pictures)
        all_scores.append(score)
        all_times.append(timing['median_ms'])
        all_cpu.append(timing['cpu_ms'])
        stages = ' '.join(f'{k} {v:.1f}' for k, v in timing.items() if k not in ('median_ms', 'cpu_ms', 'total'))
        print(f'{bag.name:28s} {score.frames:6d} {timing["median_ms"]:8.1f} {timing["cpu_ms"]:6.1f} {_pct(score.hd)} '
              f'{_pct(score.dd)} {score.false_per_frame:11.3f} {score.in_view:13d}  {stages}')
    s = DoorScore(frames=sum(x.frames for x in all_scores), in_view=sum(x.in_view for x in all_scores),
                  in_hypotheses=sum(x.in_hypotheses for x in all_scores),
                  verified=sum(x.verified for x in all_scores),
                  detections=sum(x.detections for x in all_scores),
                  false_doors=sum(x.false_doors for x in all_scores))
    print(f'{"Sigma":28s} {s.frames:6d} {statistics.median(all_times):8.1f} {statistics.median(all_cpu):6.1f} '
          f'{_pct(s.hd)} {_pct(s.dd)} '
          f'{s.false_per_frame:11.3f} {s.in_view:13d}')
    print('(Table III of the paper, Two-line: 0.86-3.02 s per frame, Hd 56.67 %, Dd 86.67 %; '
          'One-line: not used here)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
