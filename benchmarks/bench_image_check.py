#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Time image_check on the bundled bags' fisheye frames and count what it refuses.

usage: bench_image_check.py [--repeat 3] [--seeds 3] [--no-table]

Prints the median ms per 1280x960 frame of ImageCheck.check and of its block-row edge steps
(jpeg_garbage) over every fisheye frame of every bag, --repeat times each, and the machine's load.
Then the table: per kind of frame, how many image_check refused of how many tried, without the
block-row edge steps (max_block_edge_share 1) and with them: good frames (as recorded, re-encoded
at JPEG quality 50-95, decoded at 1/2 and 1/4 size, and the real frames likewise) and JPEGs with
10, 30, 100 and 1000 flipped bits in their scan data (--seeds per frame), the damaged ones split
by how much of the lens circle the damage changed.
"""
from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path
import statistics
import sys
import time

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test'))

import cv2  # noqa: E402  (sorted with the checkout's modules, below sys.path.insert)
from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.bag_reading import messages  # noqa: E402
from guidance_nodes.geometry.camera_models import fisheye_model  # noqa: E402
from guidance_nodes.image_check import ImageCheck, ImageCheckOptions  # noqa: E402
from guidance_nodes.jpeg_garbage import block_edge_steps, edge_valid  # noqa: E402
from guidance_nodes.rig import load_rig  # noqa: E402
from hostile_inputs import changed_share, damaged_and_clean  # noqa: E402
import numpy as np  # noqa: E402  (sorted with the checkout's modules, below sys.path.insert)

QUALITIES = (50, 60, 70, 80, 90, 95)
REDUCED = {2: cv2.IMREAD_REDUCED_COLOR_2, 4: cv2.IMREAD_REDUCED_COLOR_4}
FLIPS = (10, 30, 100, 1000)


def bag_frames() -> list[tuple[str, np.ndarray, list[np.ndarray]]]:
    """(bag name, lens circle, fisheye frames) of every bundled bag."""
    from msg_adapters import colour_image_to_bgr
    found = []
    for bag in sorted(p for p in paths.bags_dir().iterdir() if (p / 'metadata.yaml').is_file()):
        frames = [np.array(colour_image_to_bgr(m.msg))
                  for m in messages(bag, (topics.FISHEYE_COMPRESSED, topics.FISHEYE_IMAGE))]
        found.append((bag.name, fisheye_model(load_rig(bag / 'rig.yaml').fisheye).pixel_rays()[1],
                      frames))
    return found


def real_frames() -> list[np.ndarray]:
    """Every colour frame of the real sets (as test_image_check picks them)."""
    suffixes = ('.jpg', '.png', '.ppm')
    return [cv2.imread(str(p), cv2.IMREAD_COLOR) for folder in paths.real_data_sets()
            for p in sorted(folder.iterdir())
            if p.suffix.lower() in suffixes and 'depth' not in p.name.lower()
            and folder.name != 'deplex_tum_fr3']


def good_variants(bgr: np.ndarray) -> dict[str, np.ndarray]:
    """Return the frame as recorded, re-encoded at each quality, decoded at 1/2 and 1/4 size."""
    out = {'as recorded': bgr}
    for quality in QUALITIES:
        data = cv2.imencode('.jpg', bgr, [cv2.IMWRITE_JPEG_QUALITY, quality])[1]
        out[f'q{quality}'] = cv2.imdecode(data, cv2.IMREAD_COLOR)
        if quality == 90:
            for r, flag in REDUCED.items():
                out[f'1/{r} of q90'] = cv2.imdecode(data, flag)
    return out


def timing(bags, repeat: int) -> None:
    check = ImageCheck(bags[0][1])
    valid = edge_valid(bags[0][1])
    checks, edges = [], []
    for _ in range(repeat):
        for _, circle, frames in bags:
            for bgr in frames:
                start = time.perf_counter()
                check.check(bgr)
                checks.append(1e3 * (time.perf_counter() - start))
                start = time.perf_counter()
                block_edge_steps(bgr, valid)
                edges.append(1e3 * (time.perf_counter() - start))
    print(f'{len(checks)} frames 1280x960: ImageCheck.check median {statistics.median(checks):.2f}'
          f' ms (p90 {np.percentile(checks, 90):.2f}), of which block-row edge steps median'
          f' {statistics.median(edges):.2f} ms (p90 {np.percentile(edges, 90):.2f});'
          f' load {" ".join(f"{x:.1f}" for x in __import__("os").getloadavg())}')


def _refused(checks: tuple[ImageCheck, ImageCheck], bgr: np.ndarray) -> tuple[bool, bool]:
    return tuple(c.check(bgr) is not None for c in checks)


def _damage_kind(flips: int, changed: float) -> str:
    size = ('none' if changed == 0 else '< 0.1 %' if changed < 1e-3 else '0.1-1 %'
            if changed < 1e-2 else '> 1 %')
    return f'jpeg {flips} flips, changed {size} of circle'


def table(bags, seeds: int) -> None:
    tried, refused = Counter(), {False: Counter(), True: Counter()}
    worst_good = []
    off = ImageCheckOptions(max_block_edge_share=1.0)

    def count(kind, checks, bgr):
        tried[kind] += 1
        for new, was in zip((False, True), _refused(checks, bgr)):
            refused[new][kind] += was
    for name, circle, frames in bags:
        checks = (ImageCheck(circle, off), ImageCheck(circle))
        for i, bgr in enumerate(frames):
            for variant, frame in good_variants(bgr).items():
                count(f'good: bag {variant}', checks if frame.shape == bgr.shape else
                      (ImageCheck(None, off), ImageCheck()), frame)
                valid = edge_valid(circle) if frame.shape == bgr.shape else None
                worst_good.append((block_edge_steps(frame, valid).share, name, i, variant))
            for flips in FLIPS:
                for seed in range(seeds):
                    rng = np.random.default_rng(1000 * seed + i)
                    damaged, clean = damaged_and_clean(bgr, flips=flips, rng=rng)
                    count(_damage_kind(flips, changed_share(damaged, clean, circle)), checks,
                          damaged)
    for bgr in real_frames():
        for variant, frame in good_variants(bgr).items():
            count(f'good: real {variant}', (ImageCheck(None, off), ImageCheck()), frame)
    print(f'{"kind":48s} {"refused before":>15s} {"refused now":>12s}')
    for kind in sorted(tried):
        print(f'{kind:48s} {refused[False][kind]:7d}/{tried[kind]:<7d} '
              f'{refused[True][kind]:5d}/{tried[kind]:<6d}')
    worst_good.sort(reverse=True)
    print('largest block-row edge share of a good bag frame:',
          ', '.join(f'{s:.3f} ({n} {i} {v})' for s, n, i, v in worst_good[:3]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--repeat', type=int, default=3, help='timing passes over the frames')
    parser.add_argument('--seeds', type=int, default=3, help='damaged JPEGs per frame and kind')
    parser.add_argument('--no-table', action='store_true', help='time only')
    args = parser.parse_args()
    cv2.setNumThreads(1)
    bags = bag_frames()
    timing(bags, args.repeat)
    if not args.no_table:
        table(bags, args.seeds)


if __name__ == '__main__':
    main()
