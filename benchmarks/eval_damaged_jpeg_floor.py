#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor expanded from damaged JPEGs that image_check lets through, against the clean frame's.

usage: eval_damaged_jpeg_floor.py [--flips 10] [--seeds 3] [--bags door1 indoor8 ...]

Issue 16, point 1: a frame that carries no usable picture must expand nothing. A JPEG with a few
flipped bits whose damage image_check does not refuse still carries most of its picture; what
matters is whether the floor grown from it claims more than the picture shows. For every fisheye
frame of every bag with floor truth, JPEGs with --flips flipped bits (the seeds bench_image_check
uses) are decoded; for each one image_check passes, floor_plane + floor_expansion run offline
(the depth frame's plane, mask and obstacle points) on the clean and on the damaged frame. Printed
per damage size (share of the lens circle the damage changed) and for the worst frames: how many,
precision and recall against the truth for clean and damaged, and the floor the damaged frame adds
outside the truth (pixels, and as a share of the true floor), and the largest sector (free_space
and sectors as the graph computes them) over both the clean frame's and the truth's: free space
that neither the picture nor the scene has, claimed from the damage.
"""
from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path
import sys

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test'))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.bag_reading import messages  # noqa: E402
from guidance_nodes.floor_expansion.expander import FloorExpander  # noqa: E402
from guidance_nodes.floor_plane import classify_depth, find_floor  # noqa: E402
from guidance_nodes.free_space import compute_free_space, GridSpec  # noqa: E402
from guidance_nodes.geometry.camera_models import depth_model, fisheye_model  # noqa: E402
from guidance_nodes.image_check import ImageCheck  # noqa: E402
from guidance_nodes.rig import load_rig  # noqa: E402
from guidance_nodes.scoring.door_captures import nearest_item  # noqa: E402
from guidance_nodes.scoring.floor import read_truth_masks  # noqa: E402
from guidance_nodes.sectors import sector_free_distances  # noqa: E402
from hostile_inputs import changed_share, damaged_and_clean  # noqa: E402
from msg_adapters import colour_image_to_bgr, depth_to_metres  # noqa: E402
import numpy as np  # noqa: E402  (sorted with the checkout's modules, below sys.path.insert)


def _size(changed: float) -> str:
    return '< 1 %' if changed < 0.01 else '1-5 %' if changed < 0.05 else '> 5 %'


def _precision_recall(mask: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    hit = np.count_nonzero(mask & truth)
    return hit / max(np.count_nonzero(mask), 1), hit / max(np.count_nonzero(truth), 1)


def sectors(mask: np.ndarray, depth: tuple, rig, model) -> np.ndarray:
    """Return the five sectors' free distances (m) the graph would say for this mask."""
    plane, _mask, obstacles = depth
    spec = GridSpec()
    cells = compute_free_space(mask.view(np.uint8) * np.uint8(255), plane, rig.T_fisheye_depth,
                               model, obstacles, spec).cells
    return sector_free_distances(cells, spec.resolution_m, spec.origin_xy)


def depth_evidence(bag: Path, rig) -> dict[int, tuple]:
    """Depth stamp -> (plane, depth mask, obstacle points) of every depth frame with a floor."""
    model, out = depth_model(rig.depth), {}
    for message in messages(bag, (topics.DEPTH_IMAGE,)):
        depth_m = depth_to_metres(message.msg, rig.depth.depth_scale)
        plane, _reason = find_floor(depth_m, model)
        if plane is not None:
            mask, _points, obstacles = classify_depth(depth_m, model, plane)
            out[message.stamp_ns] = (plane, mask, obstacles)
    return out


def evaluate_bag(bag: Path, *, flips: int, seeds: int) -> list[dict]:
    """One row per damaged frame image_check passed."""
    rig = load_rig(bag / 'rig.yaml')
    model = fisheye_model(rig.fisheye)
    circle = model.pixel_rays()[1]
    check, expander = ImageCheck(circle), FloorExpander(rig)
    truth, evidence = read_truth_masks(bag), depth_evidence(bag, rig)
    true_sectors = {m.stamp_ns: np.asarray(m.msg.ranges, float)
                    for m in messages(bag, (topics.TRUTH_SECTORS,))}
    rows = []
    frames = messages(bag, (topics.FISHEYE_COMPRESSED, topics.FISHEYE_IMAGE))
    for i, message in enumerate(frames):
        depth = nearest_item(evidence, message.stamp_ns)
        true_mask = truth.get(message.stamp_ns)
        if depth is None or true_mask is None:
            continue
        bgr = np.array(colour_image_to_bgr(message.msg))
        check.check(bgr)   # the stream's good frames arm the checks that learn the lens

        def expand(image: np.ndarray) -> np.ndarray:
            plane, mask, obstacles = depth
            return expander.expand(image, plane, mask, obstacle_points=obstacles).mask
        clean_mask = None
        for seed in range(seeds):
            rng = np.random.default_rng(1000 * seed + i)
            damaged, clean = damaged_and_clean(bgr, flips=flips, rng=rng)
            if check.check(damaged) is not None:
                continue                                   # refused: expands nothing
            changed = changed_share(damaged, clean, circle)
            if changed == 0:
                continue
            clean_mask = expand(clean) if clean_mask is None else clean_mask
            damaged_mask = expand(damaged)
            added = np.count_nonzero(damaged_mask & ~clean_mask & ~true_mask)
            clean_sectors = sectors(clean_mask, depth, rig, model)
            bound = np.maximum(clean_sectors, nearest_item(true_sectors, message.stamp_ns))
            over_m = float(np.max(sectors(damaged_mask, depth, rig, model) - bound))
            rows.append({'bag': bag.name, 'frame': i, 'seed': seed, 'changed': changed,
                         'sector_over_m': over_m,
                         'clean': _precision_recall(clean_mask, true_mask),
                         'damaged': _precision_recall(damaged_mask, true_mask),
                         'added_px': added, 'added_share': added / max(true_mask.sum(), 1)})
    return rows


def report(rows: list[dict]) -> None:
    by_size = defaultdict(list)
    for row in rows:
        by_size[_size(row['changed'])].append(row)
    print(f'{"damage (circle changed)":24s} {"frames":>6s} {"P clean":>8s} {"P damaged":>9s} '
          f'{"R clean":>8s} {"R damaged":>9s} {"worst P drop":>12s} '
          f'{"most false floor added":>24s} {"largest sector over":>19s}')
    for size in ('< 1 %', '1-5 %', '> 5 %'):
        group = by_size.get(size, [])
        if not group:
            continue
        mean = {k: np.mean([r[k] for r in group], axis=0) for k in ('clean', 'damaged')}
        drop = max(r['clean'][0] - r['damaged'][0] for r in group)
        added = max(group, key=lambda r: r['added_share'])
        over = max(r['sector_over_m'] for r in group)
        print(f'{size:24s} {len(group):6d} {mean["clean"][0]:8.3f} {mean["damaged"][0]:9.3f} '
              f'{mean["clean"][1]:8.3f} {mean["damaged"][1]:9.3f} {drop:12.3f} '
              f'{added["added_px"]:9d} px ({100 * added["added_share"]:.2f} %) {over:+13.2f} m')
    print('worst frames by precision drop:')
    for row in sorted(rows, key=lambda r: r['damaged'][0] - r['clean'][0])[:5]:
        print(f'  {row["bag"]} frame {row["frame"]} seed {row["seed"]}: changed '
              f'{100 * row["changed"]:.1f} % of the circle, P {row["clean"][0]:.3f} -> '
              f'{row["damaged"][0]:.3f}, R {row["clean"][1]:.3f} -> {row["damaged"][1]:.3f}, '
              f'{row["added_px"]} px of false floor added, largest sector '
              f'{row["sector_over_m"]:+.2f} m over the clean frame\'s and the truth\'s')


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--flips', type=int, default=10, help='bits flipped per JPEG')
    parser.add_argument('--seeds', type=int, default=3, help='damaged JPEGs per frame')
    parser.add_argument('--bags', nargs='*', default=None, help='bag names (default: all)')
    args = parser.parse_args()
    bags = sorted(p for p in paths.bags_dir().iterdir() if (p / 'metadata.yaml').is_file()
                  and (args.bags is None or any(p.name.startswith(b) for b in args.bags)))
    rows = []
    for bag in bags:
        found = evaluate_bag(bag, flips=args.flips, seeds=args.seeds)
        print(f'{bag.name}: {len(found)} damaged frames passed image_check', flush=True)
        rows += found
    report(rows)


if __name__ == '__main__':
    main()
