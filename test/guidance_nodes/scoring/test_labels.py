# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Hand-made floor labels: the polygon file, its rasterised mask, the labels' own uncertainty."""
from __future__ import annotations

from pathlib import Path

from guidance_nodes.paths import real_data
from guidance_nodes.scoring.labels import label_mask
from guidance_nodes.scoring.labels import LabelError
from guidance_nodes.scoring.labels import load_labels
from guidance_nodes.scoring.labels import moved_masks
from guidance_nodes.scoring.labels import precision_recall
from guidance_nodes.scoring.labels import self_agreement
import numpy as np
import pytest
import yaml

LABELS = Path(__file__).resolve().parents[2] / 'data' / 'floor_labels'


def _write(tmp_path, polygons) -> object:
    path = tmp_path / 'set.yaml'
    path.write_text(yaml.safe_dump({'image': 'x.jpg', 'uncertainty_px': 2, 'polygons': polygons}))
    return path


def test_floor_polygons_fill_and_holes_cut_in_file_order(tmp_path):
    labels = load_labels(_write(tmp_path, [
        {'name': 'floor', 'kind': 'floor', 'points': [[10, 10], [89, 10], [89, 49], [10, 49]]},
        {'name': 'box', 'kind': 'hole', 'points': [[30, 20], [49, 20], [49, 39], [30, 39]]}]))
    mask = label_mask(labels, (60, 100))
    assert mask.sum() == 80 * 40 - 20 * 20 and mask[15, 15] and not mask[25, 35] and not mask[5, 5]
    eroded, dilated = moved_masks(mask, 2)
    assert (
        eroded.sum() < mask.sum() < dilated.sum() and not np.any(eroded & ~mask)
        and not np.any(mask & ~dilated))
    r_eroded, p_dilated = self_agreement(mask, 2)
    assert 0.7 < r_eroded < 1 and 0.7 < p_dilated < 1
    assert precision_recall(mask, mask) == (1.0, 1.0)


@pytest.mark.parametrize('polygon', [{'kind': 'wall', 'points': [[0, 0], [1, 0], [1, 1]]},
                                     {'kind': 'floor', 'points': [[0, 0], [1, 0]]}])
def test_a_bad_polygon_is_refused_with_its_name(tmp_path, polygon):
    with pytest.raises(LabelError, match='polygon'):
        load_labels(_write(tmp_path, [dict(polygon, name='p')]))


@pytest.mark.parametrize('path', sorted(LABELS.glob('*.yaml')), ids=lambda p: p.stem)
def test_every_bundled_label_file_belongs_to_a_real_image_and_covers_floor(path):
    import cv2
    labels = load_labels(path)
    image = cv2.imread(str(real_data(path.stem) / labels.image))
    assert image is not None
    mask = label_mask(labels, image.shape[:2])
    assert 0.2 < mask.mean() < 0.6 and labels.uncertainty_px > 0
