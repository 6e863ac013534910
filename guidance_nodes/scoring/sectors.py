"""Sector and free-space scores against ground truth: bin agreement, and free-cell IoU."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from guidance_nodes.geometry.camera_models import CameraModel
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.free_space import GridSpec, compute_free_space
from guidance_nodes.sectors import SECTOR_NAMES, distance_bins, free_cells


@dataclass(frozen=True)
class SectorScore:
    matches: int                          # sectors whose bin equals the truth's
    total: int                            # sectors compared (5 per paired frame)
    per_sector: dict[str, float]          # share of matches by sector name

    @property
    def share(self) -> float:
        """Share of sectors whose spoken distance bin equals the truth's (NaN without frames)."""
        return self.matches / self.total if self.total else float('nan')


def sector_bin_agreement(predicted_m: np.ndarray, truth_m: np.ndarray) -> SectorScore:
    """Compare (N, 5) predicted and true sector distances (rows paired by stamp) bin by bin."""
    pred = np.asarray(predicted_m, dtype=float).reshape(-1, len(SECTOR_NAMES))
    true = np.asarray(truth_m, dtype=float).reshape(-1, len(SECTOR_NAMES))
    if pred.shape != true.shape:
        raise ValueError(f'{len(pred)} predicted frames but {len(true)} true frames')
    same = distance_bins(pred) == distance_bins(true)
    per_sector = {name: float(same[:, i].mean()) if len(same) else float('nan')
                  for i, name in enumerate(SECTOR_NAMES)}
    return SectorScore(matches=int(same.sum()), total=int(same.size), per_sector=per_sector)


def resample_free(truth_cells: np.ndarray, truth_resolution_m: float, truth_origin_xy: tuple[float, float],
                  shape: tuple[int, int], resolution_m: float, origin_xy: tuple[float, float]) -> np.ndarray:
    """The truth's free mask at the centres of another grid's cells (outside the truth: not free)."""
    truth_free = free_cells(truth_cells)
    rows, cols = shape
    x = origin_xy[0] + (np.arange(cols) + 0.5) * resolution_m
    y = origin_xy[1] + (np.arange(rows) + 0.5) * resolution_m
    c = np.floor((x - truth_origin_xy[0]) / truth_resolution_m).astype(np.int64)
    r = np.floor((y - truth_origin_xy[1]) / truth_resolution_m).astype(np.int64)
    c_ok = (c >= 0) & (c < truth_free.shape[1])
    r_ok = (r >= 0) & (r < truth_free.shape[0])
    out = truth_free[np.clip(r, 0, truth_free.shape[0] - 1)][:, np.clip(c, 0, truth_free.shape[1] - 1)]
    return out & r_ok[:, None] & c_ok[None, :]


def free_iou(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
             truth_cells: np.ndarray, truth_resolution_m: float, truth_origin_xy: tuple[float, float], *,
             region: np.ndarray | None = None) -> float:
    """IoU of the grid's free cells with the true walkable cells, on the grid's cells (within region).

    region (bool, the grid's shape) limits the comparison, e.g. to cells ahead or in view;
    NaN when neither grid has a free cell there.
    """
    free = free_cells(cells)
    truth = resample_free(truth_cells, truth_resolution_m, truth_origin_xy, free.shape, resolution_m, origin_xy)
    if region is not None:
        free, truth = free & region, truth & region
    union = int((free | truth).sum())
    return int((free & truth).sum()) / union if union else float('nan')


def true_free_cells(truth_mask: np.ndarray, truth_plane: FloorPlane, T_fisheye_depth: np.ndarray,
                    model: CameraModel, spec: GridSpec) -> np.ndarray:
    """The true walkable grid of a simulated frame: cells whose centre the true fisheye mask shows as floor."""
    return compute_free_space(truth_mask, truth_plane, T_fisheye_depth, model, None, spec).cells == 0
