#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Fit great circles on a real fisheye picture, measure its edge pixels against them, draw them.

Prints how far the edge pixels lie from the circles.

usage: eval_fisheye_lines.py IMAGE --ocam CALIB_RESULTS.txt [--fov 185] --out PICTURE.png

Uses guidance-calibrate's fisheye line extraction with the OCamCalib model
(camera_models.OcamModel). Prints the number of lines, their lengths (arc, degrees) and the image
distance (pixels) of every edge pixel from its fitted circle drawn back through the model (median,
95th percentile, largest) and the extraction time. The picture shows each circle as a coloured arc
between its two ends, with the whole image beside a 3x crop of its centre. PICTURE.png must not
exist.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import sys
import time

import cv2

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes.calibration.fisheye_lines import (  # noqa: E402  (below sys.path.insert)
    circle_polyline,
    distance_px,
    fisheye_lines,
)
from guidance_nodes.geometry.camera_models import fisheye_model, read_ocam_calib   # noqa: E402
from guidance_nodes.rig import FisheyeIntrinsics   # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's package, below sys.path.insert)


def draw(bgr: np.ndarray, circles, model) -> np.ndarray:
    """
    Return the picture with every circle drawn, and a 3x crop of the centre.

    The circles are anti-aliased, at 1/4-pixel precision.
    """
    out = bgr.copy()
    rng = np.random.default_rng(1)
    for circle in circles:
        start, end = circle.ends
        uv = circle_polyline(circle.normal, start, end, model)
        uv = uv[np.isfinite(uv).all(axis=1)]
        colour = tuple(int(c) for c in rng.integers(40, 256, 3))
        cv2.polylines(out, [np.round(uv * 4).astype(np.int32)], False, colour, 2, cv2.LINE_AA,
                      shift=2)
    h, w = out.shape[:2]
    crop = out[h // 2 - h // 8:h // 2 + h // 8, w // 2 - w // 8:w // 2 + w // 8]
    crop = cv2.resize(crop, (h, h), interpolation=cv2.INTER_NEAREST)
    return np.concatenate([out, crop], axis=1)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('image', type=Path)
    parser.add_argument('--ocam', type=Path, required=True)
    parser.add_argument('--fov', type=float, default=185.0)
    parser.add_argument('--out', type=Path, required=True)
    args = parser.parse_args(argv)
    if args.out.exists():
        print(f'{args.out} exists already; not writing over it', file=sys.stderr)
        return 1
    calib = read_ocam_calib(args.ocam)
    model = fisheye_model(FisheyeIntrinsics('fisheye_optical_frame', calib.width, calib.height,
                                            args.fov, 'ocam',
                                            ocam_file=args.ocam.resolve()))
    bgr = cv2.imread(str(args.image))
    if bgr is None:
        print(f'cannot read {args.image}', file=sys.stderr)
        return 1
    model.pixel_rays()   # the model's ray table, made once, is not the extraction's time
    start = time.perf_counter()
    circles = fisheye_lines(bgr, model)
    elapsed = time.perf_counter() - start
    d = np.concatenate([distance_px(c, model) for c in circles]) if circles else np.array([np.nan])
    arcs = np.array([c.arc_deg for c in circles]) if circles else np.array([np.nan])
    print(
        f'{args.image.name}: {len(circles)} lines in {elapsed:.2f} s, arcs'
        f' {np.nanmedian(arcs):.1f} deg median ({np.nanmax(arcs):.1f} longest),'
        f' {sum(len(c.rays) for c in circles)} edge pixels')
    print(
        f'edge pixels from their fitted circle: median {np.nanmedian(d):.2f} px, 95th percentile '
        f'{np.nanpercentile(d, 95):.2f} px, largest {np.nanmax(d):.2f} px')
    args.out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(args.out), draw(bgr, circles, model))
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
