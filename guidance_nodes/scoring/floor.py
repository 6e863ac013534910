# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Floor scores against /ground_truth/fisheye_floor_mask: P and R over fisheye pixels, A1, A2, AR.

P = |expanded AND truth| / |expanded|, R = |expanded AND truth| / |truth| (INTERFACE.md).
A case's P and R are the means over its frames, as the paper's Table IV reports per case;
a frame with nothing expanded has no precision and is left out of the mean P (it still
counts, with R = 0, in the mean R); a frame whose truth has no floor is left out of R.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path

import cv2
from guidance_nodes.bag_reading import messages
from guidance_nodes.floor_expansion.working_grid import ray_plane_cosines
from guidance_nodes.floor_expansion.working_grid import working_grid
from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.camera_models import PinholeModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.geometry.plane_area import area_on_plane_m2
from guidance_nodes.geometry.plane_area import pinhole_floor_area_m2
from guidance_nodes.topics import TRUTH_FLOOR_MASK
from msg_adapters import image_to_array
import numpy as np

# How the measure counts areas (fixed here, whatever options the nodes run with): floor farther
# than AREA_MAX_RANGE_M counts in neither A1 nor A2; A2 sums the expanded mask in blocks of
# A2_BLOCK_PX x A2_BLOCK_PX pixels (a block is floor when most of it is).
AREA_MAX_RANGE_M = 20.0
A2_BLOCK_PX = 2


@dataclass(frozen=True)
class FloorScore:
    """One frame's (or, aggregated, one case's) floor scores."""

    precision: float      # NaN when nothing was expanded
    recall: float         # NaN when the truth has no floor
    a1_m2: float = math.nan
    a2_m2: float = math.nan
    expanded_px: int = 0
    truth_px: int = 0
    correct_px: int = 0
    frames: int = 1

    @property
    def area_ratio(self) -> float:
        """AR = A2 / A1 (NaN without a depth floor)."""
        return self.a2_m2 / self.a1_m2 if self.a1_m2 and self.a1_m2 > 0 else math.nan


def as_mask(image: np.ndarray) -> np.ndarray:
    """Return the bool mask of a mono8 (255 = floor) or bool image."""
    a = np.asarray(image)
    return a if a.dtype == bool else a >= 128


def depth_floor_area_m2(depth_mask: np.ndarray, model: PinholeModel, plane: FloorPlane) -> float:
    """
    A1: the floor area (m^2) of the depth camera's floor mask (bool).

    The plane is in the depth frame.
    """
    return pinhole_floor_area_m2(depth_mask, model, plane, max_range_m=AREA_MAX_RANGE_M)


def expanded_floor_area_m2(mask: np.ndarray, model: CameraModel,
                           plane_fisheye: FloorPlane) -> float:
    """A2: the floor area (m^2) of an expanded fisheye mask (bool), plane in the fisheye frame."""
    grid = working_grid(model, A2_BLOCK_PX)
    h, w = grid.shape
    small = cv2.resize(mask.view(np.uint8) * np.uint8(255), (w, h),
                       interpolation=cv2.INTER_AREA) > 127
    return area_on_plane_m2(ray_plane_cosines(grid, plane_fisheye)[small], grid.omega[small],
                            plane_fisheye.offset, max_range_m=AREA_MAX_RANGE_M)


def score_frame(expanded: np.ndarray, truth: np.ndarray, *, a1_m2: float = math.nan,
                a2_m2: float = math.nan) -> FloorScore:
    """P and R of one expanded mask against its truth (both (H, W), mono8 or bool)."""
    e, t = as_mask(expanded), as_mask(truth)
    if e.shape != t.shape:
        raise ValueError(
            f'expanded mask is {e.shape[1]}x{e.shape[0]}, the truth {t.shape[1]}x{t.shape[0]}'
        )
    n_e, n_t = int(np.count_nonzero(e)), int(np.count_nonzero(t))
    n_c = int(np.count_nonzero(e & t))
    return FloorScore(precision=n_c / n_e if n_e else math.nan, recall=n_c / n_t if n_t
                      else math.nan,
                      a1_m2=a1_m2, a2_m2=a2_m2, expanded_px=n_e, truth_px=n_t, correct_px=n_c)


def _mean(values: list[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return float(np.mean(finite)) if finite else math.nan


def aggregate(scores: list[FloorScore]) -> FloorScore:
    """Score a case: means of the frames' P, R, A1 and A2; pixel counts summed."""
    if not scores:
        return FloorScore(precision=math.nan, recall=math.nan, frames=0)
    return FloorScore(precision=_mean([s.precision for s in scores]),
                      recall=_mean([s.recall for s in scores]),
                      a1_m2=_mean([s.a1_m2 for s in scores]),
                      a2_m2=_mean([s.a2_m2 for s in scores]),
                      expanded_px=sum(s.expanded_px for s in scores),
                      truth_px=sum(s.truth_px for s in scores),
                      correct_px=sum(s.correct_px for s in scores), frames=len(scores))


def read_truth_masks(bag: str | Path) -> dict[int, np.ndarray]:
    """stamp_ns -> bool truth mask of every /ground_truth/fisheye_floor_mask message in a bag."""
    return {m.stamp_ns: as_mask(image_to_array(m.msg)).copy()
            for m in messages(bag, (TRUTH_FLOOR_MASK,))}


@dataclass(frozen=True)
class BagFloorScore:
    case: FloorScore
    frames: dict[int, FloorScore]     # by stamp
    missing: list[int]                # truth stamps with no expanded mask


def score_bag(bag: str | Path, expanded: dict[int, np.ndarray], *,
              areas: dict[int, tuple[float, float]] | None = None,
              truth: dict[int, np.ndarray] | None = None) -> BagFloorScore:
    """
    Score expanded masks (by fisheye stamp) against a bag's truth; areas: stamp -> (A1, A2).

    A truth frame without an expanded mask counts as nothing expanded (R = 0) and is listed
    in `missing`; expanded masks without truth are ignored.
    """
    truth = read_truth_masks(bag) if truth is None else truth
    if not truth:
        raise ValueError(f'{bag} has no {TRUTH_FLOOR_MASK}')
    frames, missing = {}, []
    for stamp, t in sorted(truth.items()):
        e = expanded.get(stamp)
        if e is None:
            missing.append(stamp)
            e = np.zeros(t.shape, bool)
        a1, a2 = (areas or {}).get(stamp, (math.nan, math.nan))
        frames[stamp] = score_frame(e, t, a1_m2=a1, a2_m2=a2)
    return BagFloorScore(case=aggregate(list(frames.values())), frames=frames, missing=missing)


def table_row(name: str, score: FloorScore) -> str:
    """One line of the paper's Table IV: case, P, R, A1, A2, AR."""
    return (f'{name:28s} {score.precision:6.3f} {score.recall:6.3f} {score.a1_m2:7.3f} '
            f'{score.a2_m2:8.3f} {score.area_ratio:7.3f}')


TABLE_HEADER = f'{"case":28s} {"P":>6s} {"R":>6s} {"A1 m2":>7s} {"A2 m2":>8s} {"AR":>7s}'
