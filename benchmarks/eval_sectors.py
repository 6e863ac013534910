#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Where the sector errors come from: the same captures scored with truer and truer inputs.

usage: .venv/bin/python benchmarks/eval_sectors.py [BAG ...]   (default: every bundled bag with
sector truth)

Per case, the share of sectors whose distance bin equals /ground_truth/sectors when the grid is
built (free_space.compute_free_space, then sectors.sector_free_distances, as the graph does) from
  truth      the true floor mask and the true plane, no obstacle points (the grid and the
             strip definition alone; the truth is "perfect perception", so this should be ~1)
  plane      the true floor mask with the pipeline's plane and obstacle points (stage 1)
  pipeline   the pipeline's expanded mask, plane and obstacle points (stage 1 and stage 2)
and, for the pipeline, how the wrong bins are off (too short / too long) per sector.
"""
from __future__ import annotations

import one_blas_thread  # noqa: F401  (first: before numpy loads)

import argparse  # noqa: I100  (after one_blas_thread, which must come before numpy)
from collections import Counter, defaultdict
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes import paths, topics  # noqa: E402
from guidance_nodes.bag_reading import messages  # noqa: E402
from guidance_nodes.floor_expansion.expander import FloorExpander  # noqa: E402
from guidance_nodes.floor_plane import FloorEstimator  # noqa: E402
from guidance_nodes.floor_plane_options import FloorOptions  # noqa: E402
from guidance_nodes.free_space import compute_free_space, GridSpec  # noqa: E402
from guidance_nodes.geometry.camera_models import depth_model, fisheye_model  # noqa: E402
from guidance_nodes.plane_message import transform_to_floor_plane  # noqa: E402
from guidance_nodes.rig import load_rig  # noqa: E402
from guidance_nodes.scoring.door_captures import nearest_item  # noqa: E402
from guidance_nodes.scoring.floor import as_mask  # noqa: E402
from guidance_nodes.sectors import distance_bins, sector_free_distances, SECTOR_NAMES  # noqa: E402
from guidance_nodes.stamp_pairing import seconds_to_ns, StampCache  # noqa: E402
from msg_adapters import colour_image_to_bgr, depth_to_metres, image_to_array  # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's packages, below sys.path.insert)

TRUTH_PLANE = '/ground_truth/floor_plane'
PAIR_TOLERANCE_S = 0.04
VARIANTS = ('truth', 'plane', 'pipeline')


def read_case(bag: Path) -> dict[str, dict[int, object]]:
    """
    Read a case: topic -> stamp -> decoded message content.

    The contents: depth metres, BGR, masks, planes, sector ranges.
    """
    rig = load_rig(bag / 'rig.yaml')
    out: dict[str, dict[int, object]] = defaultdict(dict)
    wanted = {topics.DEPTH_IMAGE, topics.FISHEYE_IMAGE, topics.FISHEYE_COMPRESSED,
              topics.TRUTH_FLOOR_MASK,
              topics.TRUTH_SECTORS, TRUTH_PLANE}
    for message in messages(bag, wanted):
        msg, stamp = message.msg, message.stamp_ns
        if message.topic == topics.DEPTH_IMAGE:
            out['depth'][stamp] = depth_to_metres(msg, rig.depth.depth_scale)
        elif message.topic == topics.TRUTH_FLOOR_MASK:
            out['mask'][stamp] = as_mask(image_to_array(msg)).astype(np.uint8) * 255
        elif message.topic == topics.TRUTH_SECTORS:
            out['sectors'][stamp] = np.asarray(msg.ranges, float)
        elif message.topic == TRUTH_PLANE:
            out['plane'][stamp] = transform_to_floor_plane(msg)
        else:
            out['bgr'][stamp] = colour_image_to_bgr(msg)
    return out


def evaluate(bag: Path) -> tuple[dict[str, list[np.ndarray]], list[np.ndarray]]:
    """Per variant the (5,) bool 'bin matches' rows, and the pipeline's (5,) bin differences."""
    rig = load_rig(bag / 'rig.yaml')
    model, spec = fisheye_model(rig.fisheye), GridSpec()
    data = read_case(bag)
    estimator = FloorEstimator.from_options(depth_model(rig.depth), FloorOptions(),
                                            mount=rig.mount)
    expander = FloorExpander(rig)
    stage1 = StampCache(seconds_to_ns(PAIR_TOLERANCE_S), capacity=64)
    matches: dict[str, list[np.ndarray]] = defaultdict(list)
    differences = []
    events = sorted([(s, 0) for s in data['depth']] + [(s, 1) for s in data['bgr']])
    for stamp, kind in events:
        if kind == 0:
            stage1.put(stamp, estimator.process(data['depth'][stamp], stamp))
            continue
        found = stage1.nearest(stamp)
        if stamp not in data['sectors'] or found is None:
            continue
        result = found[1]
        true_bins = distance_bins(data['sectors'][stamp])
        expansion = expander.expand(data['bgr'][stamp], result.plane, result.floor_mask,
                                    obstacle_points=result.obstacle_points)
        true_plane = nearest_item(data['plane'], stamp)
        inputs = {'truth': (data['mask'][stamp], true_plane, None),
                  'plane': (data['mask'][stamp], result.plane, result.obstacle_points),
                  'pipeline': (as_mask(expansion.mask).astype(np.uint8) * 255, result.plane,
                               result.obstacle_points)}
        for name, (mask, plane, obstacles) in inputs.items():
            grid = compute_free_space(mask, plane, rig.T_fisheye_depth, model, obstacles, spec)
            bins = distance_bins(sector_free_distances(grid.cells, spec.resolution_m,
                                                       spec.origin_xy))
            matches[name].append(bins == true_bins)
            if name == 'pipeline':
                differences.append(bins - true_bins)
    return matches, differences


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('bags', nargs='*', type=Path)
    args = parser.parse_args()
    bags = args.bags or sorted(p.parent for p in paths.bags_dir().glob('*/metadata.yaml'))
    print(f'{"case":26s} frames ' + ' '.join(f'{v:>8s}' for v in VARIANTS)
          + '   pipeline misses by sector')
    totals: dict[str, list[np.ndarray]] = defaultdict(list)
    all_diffs = []
    for bag in bags:
        matches, diffs = evaluate(bag)
        if not diffs:
            continue
        for name in VARIANTS:
            totals[name] += matches[name]
        all_diffs += diffs
        misses = ' '.join(f'{n}:{int((~np.array(matches["pipeline"])[:, i]).sum())}'
                          for i, n in enumerate(SECTOR_NAMES))
        print(f'{bag.name:26s} {len(diffs):6d} '
              + ' '.join(f'{np.mean(matches[v]):8.3f}' for v in VARIANTS) + f'   {misses}')
    print(f'{"all":26s} {len(all_diffs):6d} ' + ' '.join(f'{np.mean(totals[v]):8.3f}'
                                                         for v in VARIANTS))
    off = Counter(int(d) for row in all_diffs for d in row if d)
    print('pipeline bins off by (predicted - true, in bins): '
          + ', '.join(f'{k:+d}: {off[k]}' for k in sorted(off)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
