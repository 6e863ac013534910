# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Hand-made floor labels of real images.

Polygons in a YAML file, rasterised to a mask, with their uncertainty.

A label file (test/data/floor_labels/<set>.yaml):

    image: img0.jpg                 # in guidance_nodes.paths.real_data(set)
    uncertainty_px: 6               # how far the drawn border may be off the true one
    polygons:                       # drawn in order: floor fills, holes cut (a later polygon wins)
      - {name: floor, kind: floor, points: [[x, y], ...]}
      - {name: marker, kind: hole, points: [[x, y], ...]}

Points are (u, v) = (column, row) pixels of the full image. The labels' own uncertainty is the
score of the mask against itself moved by uncertainty_px: eroded (precision 1, recall < 1) and
dilated (recall 1, precision < 1); a score of the expansion means as much as those allow.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
from guidance_nodes.errors import GuidanceError
import numpy as np
import yaml

KINDS = ('floor', 'hole')


class LabelError(GuidanceError):
    """A label file that cannot be read as floor polygons."""


@dataclass(frozen=True)
class Polygon:
    name: str
    kind: str                       # 'floor' or 'hole'
    points: np.ndarray              # (N, 2) float (u, v)


@dataclass(frozen=True)
class FloorLabels:
    image: str
    uncertainty_px: int
    polygons: tuple[Polygon, ...]
    source: Path | None = None


def load_labels(path: str | Path) -> FloorLabels:
    """Read and check a label file (LabelError naming the file and polygon when it is wrong)."""
    path = Path(path)
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or not isinstance(data.get('polygons'), list):
        raise LabelError(
            f'{path}: a mapping with image, uncertainty_px and a list of polygons is expected'
        )
    polygons = []
    for k, item in enumerate(data['polygons']):
        name = str(item.get('name', k))
        points = np.asarray(item.get('points', []), float)
        if (
            item.get('kind') not in KINDS or points.ndim != 2 or points.shape[1] != 2
            or len(points) < 3
        ):
            raise LabelError(
                f'{path}: polygon {name} needs kind floor|hole and at least 3 [u, v] points'
            )
        polygons.append(Polygon(name, item['kind'], points))
    return FloorLabels(image=str(data['image']), uncertainty_px=int(data.get('uncertainty_px', 0)),
                       polygons=tuple(polygons), source=path)


def label_mask(labels: FloorLabels, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: the floor polygons filled, the holes cut, in file order."""
    out = np.zeros(shape, np.uint8)
    for polygon in labels.polygons:
        cv2.fillPoly(out, [np.round(polygon.points).astype(np.int32)], 1 if polygon.kind == 'floor'
                     else 0)
    return out.astype(bool)


def moved_masks(mask: np.ndarray, px: int) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the mask eroded and dilated by px pixels (a disc).

    Its border moved inwards and outwards.
    """
    if px <= 0:
        return mask.copy(), mask.copy()
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * px + 1, 2 * px + 1))
    m = mask.view(np.uint8)
    return cv2.erode(m, disc).astype(bool), cv2.dilate(m, disc).astype(bool)


def precision_recall(expanded: np.ndarray, truth: np.ndarray, within: np.ndarray
                     | None = None) -> tuple[float, float]:
    """
    Compute P and R of a mask against the labels.

    Only pixels within `within` count, e.g. the image circle.
    """
    if within is not None:
        expanded, truth = expanded & within, truth & within
    hit = np.count_nonzero(expanded & truth)
    return hit / max(np.count_nonzero(expanded), 1), hit / max(np.count_nonzero(truth), 1)


def self_agreement(mask: np.ndarray, px: int, within: np.ndarray
                   | None = None) -> tuple[float, float]:
    """
    (R of the mask eroded by px, P of the mask dilated by px) against the mask.

    How far a score may fall from 1 by the labels' own uncertainty alone.
    """
    eroded, dilated = moved_masks(mask, px)
    return precision_recall(eroded, mask, within)[1], precision_recall(dilated, mask, within)[0]


__all__ = ['FloorLabels', 'LabelError', 'Polygon', 'label_mask', 'load_labels', 'moved_masks',
           'precision_recall',
           'self_agreement']
