# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Sector and grid scores against ground truth.

Bin agreement; free-cell IoU with the simulator's walkable cells.
"""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.rig import Rig
from guidance_nodes.sectors import distance_bins
from guidance_nodes.sectors import free_cells
from guidance_nodes.sectors import SECTOR_NAMES
from guidance_nodes.sim import truth
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import build_world
from guidance_nodes.sim.motion import fisheye_pose
import numpy as np

# a sector this much farther than the truth (and a bin farther) claims free space falsely
OVERCLAIM_M = 0.5


@dataclass(frozen=True)
class SectorScore:
    matches: int                          # sectors whose bin equals the truth's
    total: int                            # sectors compared (5 per paired frame)
    per_sector: dict[str, float]          # share of matches by sector name
    # sectors spoken a bin farther than the truth and > OVERCLAIM_M past it
    overclaimed: int = 0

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
    # False-free: free space claimed where there is none (past a wall, over a drop), not a near
    # miss.
    over = (distance_bins(pred) > distance_bins(true)) & (pred > true + OVERCLAIM_M)
    return SectorScore(matches=int(same.sum()), total=int(same.size), per_sector=per_sector,
                       overclaimed=int(over.sum()))


def resample_free(truth_cells: np.ndarray, truth_resolution_m: float,
                  truth_origin_xy: tuple[float, float],
                  shape: tuple[int, int], resolution_m: float,
                  origin_xy: tuple[float, float]) -> np.ndarray:
    """
    Sample the truth's free mask at the centres of another grid's cells.

    Outside the truth: not free.
    """
    truth_free = free_cells(truth_cells)
    rows, cols = shape
    x = origin_xy[0] + (np.arange(cols) + 0.5) * resolution_m
    y = origin_xy[1] + (np.arange(rows) + 0.5) * resolution_m
    c = np.floor((x - truth_origin_xy[0]) / truth_resolution_m).astype(np.int64)
    r = np.floor((y - truth_origin_xy[1]) / truth_resolution_m).astype(np.int64)
    c_ok = (c >= 0) & (c < truth_free.shape[1])
    r_ok = (r >= 0) & (r < truth_free.shape[0])
    out = truth_free[np.clip(r, 0, truth_free.shape[0] - 1)][:,
                                                             np.clip(c, 0, truth_free.shape[1]
                                                                     - 1)]
    return out & r_ok[:, None] & c_ok[None, :]


def free_iou(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
             truth_cells: np.ndarray, truth_resolution_m: float,
             truth_origin_xy: tuple[float, float], *,
             region: np.ndarray | None = None) -> float:
    """
    Compute the IoU of the grid's free cells with the true walkable cells, on the grid's cells.

    region (bool, the grid's shape) limits the comparison, e.g. to cells ahead or in view;
    NaN when neither grid has a free cell there.
    """
    free = free_cells(cells)
    truth = resample_free(truth_cells, truth_resolution_m, truth_origin_xy, free.shape,
                          resolution_m, origin_xy)
    if region is not None:
        free, truth = free & region, truth & region
    union = int((free | truth).sum())
    return int((free & truth).sum()) / union if union else float('nan')


class WalkableTruth:
    """
    The simulator's own walkable cells for the frames of one simulated case.

    The case's scene is rebuilt from the seed.
    """

    def __init__(self, case_name: str, rig: Rig) -> None:
        self.world = build_world(get_case(case_name))
        self.walkable = truth.WalkableMap(self.world.scene)
        self.rig, self.model = rig, fisheye_model(rig.fisheye)

    def cells(self, stamp_ns: int, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """
        (len(y_m), len(x_m)) bool.

        Walkable floor in the fisheye's view at cell centres of user_footprint.
        """
        pose = self.world.pose_at(stamp_ns)
        _T_depth_footprint, T_world_footprint = truth.footprint_in_world(pose.T_world_depth)
        T_world_fisheye = fisheye_pose(pose.T_world_depth, self.rig.T_fisheye_depth)
        return truth.walkable_cells_in_view(self.world.scene, self.walkable, T_world_fisheye,
                                            T_world_footprint,
                                            self.model, x_m, y_m)


def grid_iou(cells: np.ndarray, resolution_m: float, origin_xy: tuple[float, float],
             walkable: WalkableTruth,
             stamp_ns: int) -> float:
    """
    Compute the IoU of an OccupancyGrid's free cells with the simulator's walkable cells.

    Both at the same cell centres.
    """
    rows, cols = cells.shape
    x_m = origin_xy[0] + (np.arange(cols) + 0.5) * resolution_m
    y_m = origin_xy[1] + (np.arange(rows) + 0.5) * resolution_m
    return free_iou(cells, resolution_m, origin_xy, walkable.cells(stamp_ns, x_m, y_m),
                    resolution_m, origin_xy)
