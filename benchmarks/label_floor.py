#!/usr/bin/env python3
# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Draw hand-made floor polygons on their real image, to check them by eye while labelling.

usage: label_floor.py LABELS.yaml --out PICTURE.png [--crop U0 V0 U1 V1] [--scale S] [--enhance]

The polygons of LABELS.yaml (guidance_nodes.scoring.labels) on the image: the floor tinted green,
holes red, the uncertainty band (the border moved by uncertainty_px either way) yellow, every
vertex numbered, a 50 px grid with its coordinates; --crop cuts a part of the full image (full-size
pixel coordinates), --scale zooms it, --enhance equalises the brightness locally (CLAHE) so that
dim borders (the wall's foot at the rim) show.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import sys

import cv2

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes.paths import real_data   # noqa: E402
from guidance_nodes.scoring.labels import label_mask, load_labels, moved_masks   # noqa: E402
import numpy as np  # noqa: E402  (sorted after the checkout's package, below sys.path.insert)

GRID_PX = 50


def enhanced(bgr: np.ndarray) -> np.ndarray:
    """Local contrast equalised on the lightness (CLAHE)."""
    lab = cv2.cvtColor(bgr, cv2.COLOR_BGR2LAB)
    lab[..., 0] = cv2.createCLAHE(clipLimit=3.0, tileGridSize=(16, 16)).apply(lab[..., 0])
    return cv2.cvtColor(lab, cv2.COLOR_LAB2BGR)


def picture(bgr: np.ndarray, labels, *, crop=None, scale: float = 1.0) -> np.ndarray:
    mask = label_mask(labels, bgr.shape[:2])
    inner, outer = moved_masks(mask, labels.uncertainty_px)
    out = bgr.copy()
    for sel, colour, alpha in ((mask, (0, 200, 0), 0.3), (outer & ~inner, (0, 230, 230), 0.35)):
        out[sel] = ((1 - alpha) * out[sel] + alpha * np.array(colour)).astype(np.uint8)
    u0, v0, u1, v1 = crop or (0, 0, bgr.shape[1], bgr.shape[0])
    out = cv2.resize(out[v0:v1, u0:u1], None, fx=scale, fy=scale, interpolation=cv2.INTER_LINEAR)
    for polygon in labels.polygons:
        pts = np.round((polygon.points - (u0, v0)) * scale).astype(np.int32)
        colour = (0, 255, 0) if polygon.kind == 'floor' else (0, 0, 255)
        cv2.polylines(out, [pts], True, colour, 1)
        for k, (x, y) in enumerate(pts):
            cv2.circle(out, (int(x), int(y)), 3, colour, -1)
            cv2.putText(out, f'{polygon.name[:1]}{k}', (int(x) + 4, int(y) - 4),
                        cv2.FONT_HERSHEY_PLAIN, 0.9, colour, 1)
    for u in range((u0 // GRID_PX + 1) * GRID_PX, u1, GRID_PX):
        x = int((u - u0) * scale)
        cv2.line(out, (x, 0), (x, 6), (255, 255, 0), 1)
        cv2.putText(out, str(u), (x + 1, 16), cv2.FONT_HERSHEY_PLAIN, 0.8, (255, 255, 0), 1)
    for v in range((v0 // GRID_PX + 1) * GRID_PX, v1, GRID_PX):
        y = int((v - v0) * scale)
        cv2.line(out, (0, y), (6, y), (255, 255, 0), 1)
        cv2.putText(out, str(v), (8, y + 4), cv2.FONT_HERSHEY_PLAIN, 0.8, (255, 255, 0), 1)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('labels', type=Path)
    parser.add_argument('--out', type=Path, required=True)
    parser.add_argument('--crop', type=int, nargs=4, metavar=('U0', 'V0', 'U1', 'V1'))
    parser.add_argument('--scale', type=float, default=1.0)
    parser.add_argument('--enhance', action='store_true')
    args = parser.parse_args(argv)
    labels = load_labels(args.labels)
    image = real_data(args.labels.stem) / labels.image
    bgr = cv2.imread(str(image))
    if bgr is None:
        print(f'cannot read {image}', file=sys.stderr)
        return 1
    if args.enhance:
        bgr = enhanced(bgr)
    cv2.imwrite(str(args.out), picture(bgr, labels, crop=args.crop, scale=args.scale))
    return 0


if __name__ == '__main__':
    sys.exit(main())
