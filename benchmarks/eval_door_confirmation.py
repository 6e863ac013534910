# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
What the door tracker's confirmation costs on the bundled bags.

And whether agreeing hypotheses could confirm a door sooner without publishing false ones.

Usage: .venv/bin/python benchmarks/eval_door_confirmation.py REC_DIR [--bags DIR] [--cache DIR]
                                                             [CASE ...] [-- KEY=VALUE ...]

REC_DIR is a recorded replay of the bags (benchmarks/record_bags.py). Per case the detector runs
offline on each capture with the floor that replay made (scoring.door_table, as the node is given
it; kept in --cache DIR/<case>.pkl), and the DoorTracker runs over its results as the node runs it.
It prints per case with doors in view or false doors the in-view doors found per capture (a door
counts per capture, as the scorer does) and the false doors: every verified door published at once
(untracked), the tracker with confirm_captures 1, and with the options (KEY=VALUE: tracker options,
e.g. confirm_captures=2); then pooled, the captures the confirmation loses (before a later
confirmation, or of a door verified once only), and how often an on-wall hypothesis is corroborated
by the rules a faster confirmation could use, for the hypotheses at a true door and at no door: a
hypothesis of the other kind at the same place in the same capture, or any hypothesis within 0.6 m
in the previous capture. A false door can only be a verified hypothesis, so a rule that
corroborates false hypotheses about as often as true ones would let that share of single false
verifications through.
"""
from __future__ import annotations

import argparse
import ast
import math
from pathlib import Path
import pickle
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes import paths  # noqa: E402
from guidance_nodes.doors.detector import Door, DoorDetector, DoorResult  # noqa: E402
from guidance_nodes.doors.tracker import DoorTracker, TrackerOptions  # noqa: E402
from guidance_nodes.options import with_values  # noqa: E402
from guidance_nodes.scoring.door_captures import bag_rig, read_captures  # noqa: E402
from guidance_nodes.scoring.door_table import detect_capture  # noqa: E402
from guidance_nodes.scoring.doors import (  # noqa: E402  (below sys.path.insert)
    DoorScore,
    is_match,
    pool,
    score_frame,
    total,
    true_door_tracks,
)

# (stamp ns, true door poses, (verified doors, on-wall hypotheses) or None where not looked at)
Row = tuple[int, list, tuple[list[Door], list[Door]] | None]
SAME_PLACE_M, PREVIOUS_CAPTURE_M, SAME_YAW_DEG, SAME_WIDTH_M = 0.3, 0.6, 15.0, 0.3


def detected_rows(bag: Path, recording: Path, cache: Path | None) -> list[Row]:
    """
    Return the detector's doors and hypotheses per capture on the recorded floor.

    Cached when asked.
    """
    path = cache / f'{bag.name}.pkl' if cache else None
    if path is not None and path.is_file():
        return pickle.loads(path.read_bytes())
    rig = bag_rig(recording)
    detector = DoorDetector()
    rows = []
    for capture in read_captures(bag, rig, floor='recorded', recording=recording):
        result = detect_capture(detector, capture, rig)
        rows.append((capture.stamp_ns, capture.truth, None if result is None
                     else (result.doors, result.candidates)))
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(pickle.dumps(rows))
    return rows


def published(rows: list[Row], options: TrackerOptions | None) -> list[list]:
    """
    Return per capture the door poses published.

    By the tracker, or (options None) every verified door.
    """
    tracker = DoorTracker(options=options) if options is not None else None
    out = []
    for stamp, _truth, found in rows:
        if tracker is None:
            out.append([d.pose_matrix() for d in (found[0] if found else [])])
            continue
        result = None if found is None else DoorResult(doors=list(found[0]),
                                                       candidates=list(found[1]))
        out.append([t.door.pose_matrix() for t in tracker.update(stamp, result)])
    return out


def found_score(rows: list[Row], poses: list[list]) -> DoorScore:
    return total(score_frame(truth, doors, doors) for (_s, truth, _f), doors in zip(rows, poses))


def lost_captures(rows: list[Row], fast: list[list], slow: list[list]) -> tuple[int, int]:
    """
    Count the captures of true doors that `slow` publishes later than `fast`, or never.

    Returns (captures of a true door published by `fast` but not `slow` before `slow` publishes
    it at all, those of a true door `slow` never publishes).
    """
    before = never = 0
    for track in true_door_tracks([truth for _s, truth, _f in rows]):
        hits = [[k for k, i in track if any(is_match(p, rows[k][1][i])
                                            for p in poses[k])] for poses in (fast, slow)]
        for k in sorted(set(hits[0]) - set(hits[1])):
            never += not hits[1]
            before += bool(hits[1]) and k < min(hits[1])
    return before, never


def _near(a: Door, b: Door, distance_m: float) -> bool:
    dyaw = abs((a.yaw_rad - b.yaw_rad + math.pi) % (2 * math.pi) - math.pi)
    return (math.dist(a.centre_xyz[:2], b.centre_xyz[:2]) <= distance_m
            and dyaw <= math.radians(SAME_YAW_DEG)
            and abs(a.width_m - b.width_m) <= SAME_WIDTH_M)


def corroboration(rows: list[Row]) -> dict[str, list[int]]:
    """
    Count the on-wall hypotheses at true doors and at no door, and those corroborated.

    Returns {'true' / 'false': [hypotheses, by the other kind in the same capture, by the previous
    capture]}.
    """
    out = {'true': [0, 0, 0], 'false': [0, 0, 0]}
    for k, (_stamp, truth, found) in enumerate(rows):
        if found is None:
            continue
        hypotheses = found[1]
        previous = rows[k - 1][2][1] if k and rows[k - 1][2] else []
        for h in hypotheses:
            counts = out['true' if any(is_match(h.pose_matrix(), t) for t in truth) else 'false']
            counts[0] += 1
            counts[1] += any(o is not h and o.hypothesis != h.hypothesis
                             and _near(o, h, SAME_PLACE_M)
                             for o in hypotheses)
            counts[2] += any(_near(o, h, PREVIOUS_CAPTURE_M) for o in previous)
    return out


def _cell(score: DoorScore) -> str:
    return f'{score.verified:3d} / {score.in_view:3d} f {score.false_doors}'


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    settings = argv[argv.index('--') + 1:] if '--' in argv else []
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('recordings', type=Path)
    parser.add_argument('cases', nargs='*')
    parser.add_argument('--bags', type=Path, default=None,
                        help='the input bags (default: the bundled bags/)')
    parser.add_argument('--cache', type=Path, default=None,
                        help='keep / reuse the detections here')
    args = parser.parse_args(argv[:argv.index('--')] if '--' in argv else argv)
    options = with_values(TrackerOptions(), {k: ast.literal_eval(v) for k,
                                             v in (s.split('=', 1) for s in settings)})
    bags = sorted(p.parent for p in (args.bags or paths.bags_dir()).glob('*/metadata.yaml')
                  if (args.recordings / p.parent.name).is_dir()
                  and (not args.cases or p.parent.name in args.cases))
    print(
        f'{"case":26s} {"untracked":>17s} {"confirm 1":>17s} {"tracker":>17s}  '
        f' ({settings or "defaults"})')
    pooled, lost, rules = [[], [], []], [0, 0], {'true': [0, 0, 0], 'false': [0, 0, 0]}
    for bag in bags:
        rows = detected_rows(bag, args.recordings / bag.name, args.cache)
        poses = [published(rows, o) for o in (None, with_values(options, {'confirm_captures': 1}),
                                              options)]
        scores = [found_score(rows, p) for p in poses]
        # every case: the false ones stand anywhere
        for kind, counts in corroboration(rows).items():
            rules[kind] = [a + b for a, b in zip(rules[kind], counts)]
        if not any(s.in_view or s.false_doors for s in scores):
            continue
        print(f'{bag.name:26s} ' + ' '.join(f'{_cell(s):>17s}' for s in scores))
        for k, s in enumerate(scores):
            pooled[k].append(s)
        lost = [a + b for a, b in zip(lost, lost_captures(rows, poses[1], poses[2]))]
    print(f'{"pooled":26s} ' + ' '.join(f'{_cell(pool(p)):>17s}' for p in pooled))
    print(
        f'captures the confirmation loses: {lost[0]} before a later confirmation, {lost[1]} of'
        ' doors never confirmed')
    for kind, (n, same, previous) in rules.items():
        print(
            f'{kind} hypotheses {n}: corroborated by the other kind in the capture'
            f' {same / max(n, 1):.2f}, by a hypothesis of the previous capture'
            f' {previous / max(n, 1):.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
