# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Compare two recorded replays (output bags) of the same inputs, topic by topic and stamp by stamp.

    .venv/bin/python benchmarks/compare_recordings.py BEFORE_DIR AFTER_DIR

Each directory holds one recorded output bag per case (as `guidance-launch replay BAG --lockstep
--record DIR/CASE` writes them). Prints, per case: expanded floor masks that differ (and by how
many pixels), sectors that differ, door poses that differ, and the command sequences when they
are not the same. Exit status 0 when every compared output is equal, 1 otherwise.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import sys

from guidance_nodes import topics
from guidance_nodes.bag_reading import by_stamp
from guidance_nodes.bag_reading import read_topics
from msg_adapters import image_to_array
from msg_adapters import pose_array_to_matrices
import numpy as np

COMPARED = (topics.FLOOR_EXPANDED_MASK, topics.GUIDANCE_SECTORS, topics.DOOR_POSES,
            topics.GUIDANCE_COMMAND)


def compare_case(before: Path, after: Path) -> list[str]:
    """Differences between two recordings of one case, one line each (empty: the same)."""
    a, b = read_topics(before, COMPARED), read_topics(after, COMPARED)
    lines = []
    masks_a, masks_b = by_stamp(a[topics.FLOOR_EXPANDED_MASK]), by_stamp(
        b[topics.FLOOR_EXPANDED_MASK]
    )
    if set(masks_a) != set(masks_b):
        lines.append(f'mask stamps differ: {len(masks_a)} vs {len(masks_b)}')
    for stamp in sorted(set(masks_a) & set(masks_b)):
        diff = int(
            np.count_nonzero(
                (image_to_array(masks_a[stamp]) > 127) != (image_to_array(masks_b[stamp]) > 127)
            )
        )
        if diff:
            lines.append(f'mask {stamp}: {diff} pixels differ')
    sec_a, sec_b = by_stamp(a[topics.GUIDANCE_SECTORS]), by_stamp(b[topics.GUIDANCE_SECTORS])
    for stamp in sorted(set(sec_a) | set(sec_b)):
        ra = np.asarray(sec_a[stamp].ranges) if stamp in sec_a else None
        rb = np.asarray(sec_b[stamp].ranges) if stamp in sec_b else None
        if ra is None or rb is None or not np.allclose(ra, rb, atol=1e-4, equal_nan=True):
            lines.append(f'sectors {stamp}: {ra} vs {rb}')
    doors_a, doors_b = by_stamp(a[topics.DOOR_POSES]), by_stamp(b[topics.DOOR_POSES])
    for stamp in sorted(set(doors_a) | set(doors_b)):
        pa = pose_array_to_matrices(doors_a[stamp]) if stamp in doors_a else None
        pb = pose_array_to_matrices(doors_b[stamp]) if stamp in doors_b else None
        same = pa is not None and pb is not None and len(pa) == len(pb) and all(
            np.allclose(x, y, atol=1e-4) for x, y in zip(pa, pb))
        if not same:
            lines.append(
                f'doors {stamp}: {0 if pa is None else len(pa)} vs {0 if pb is None else len(pb)}'
                ' poses')
    cmd_a = [m.msg.data for m in a[topics.GUIDANCE_COMMAND]]
    cmd_b = [m.msg.data for m in b[topics.GUIDANCE_COMMAND]]
    if cmd_a != cmd_b:
        lines.append(f'commands: {cmd_a} vs {cmd_b}')
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('before', type=Path)
    parser.add_argument('after', type=Path)
    args = parser.parse_args(argv)
    cases = sorted(p.name for p in args.before.iterdir() if (p / 'metadata.yaml').is_file())
    differing = 0
    for case in cases:
        if not (args.after / case / 'metadata.yaml').is_file():
            print(f'{case}: missing in {args.after}')
            differing += 1
            continue
        lines = compare_case(args.before / case, args.after / case)
        print(f'{case}: {"same" if not lines else f"{len(lines)} differences"}')
        for line in lines[:20]:
            print(f'  {line}')
        differing += bool(lines)
    print(f'{len(cases) - differing} of {len(cases)} cases the same')
    return 1 if differing else 0


if __name__ == '__main__':
    sys.exit(main())
