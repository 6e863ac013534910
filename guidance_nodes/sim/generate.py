# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""From a case to frames: poses, sensor images and ground truth, in stamp order."""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace
from typing import Iterator

from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.rig import Rig
from guidance_nodes.sim import palette as P
from guidance_nodes.sim import truth
from guidance_nodes.sim.cases import Case
from guidance_nodes.sim.depth_sensor import render_depth
from guidance_nodes.sim.motion import fisheye_pose
from guidance_nodes.sim.motion import Gait
from guidance_nodes.sim.motion import rig_pose
from guidance_nodes.sim.motion import RigPose
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.motion import wearer_body
from guidance_nodes.sim.scene import Scene
from guidance_nodes.sim.sensors import render_fisheye
import numpy as np

BASE_STAMP_NS = 1_700_000_000_000_000_000
UNPAIRED_DEPTH_HZ = 30.0
UNPAIRED_FISHEYE_HZ = 15.0
UNPAIRED_FISHEYE_OFFSET_NS = 11_000_000   # the fisheye's clock is not the depth camera's


@dataclass
class DepthSample:
    stamp_ns: int
    depth_units: np.ndarray        # uint16 (H, W)
    T_world_depth: np.ndarray
    T_depth_footprint: np.ndarray  # of the true floor plane


@dataclass
class FisheyeSample:
    stamp_ns: int
    bgr: np.ndarray
    floor_mask: np.ndarray         # mono8, 255 = walkable floor
    doors: list                    # truth.DoorTruth
    sectors_m: np.ndarray          # (5,) [Right .. Left]
    T_world_fisheye: np.ndarray
    T_world_footprint: np.ndarray


def case_stamps(case: Case) -> tuple[list[int], list[int]]:
    """Depth and fisheye stamps (ns): shared when paired, 30 Hz / 15 Hz apart otherwise."""
    start = BASE_STAMP_NS + case.seed * 1_000_000_000
    if case.paired:
        stamps = [start + int(round(k * 1e9 / case.rate_hz)) for k in range(case.frames)]
        return stamps, stamps
    fish = [start + UNPAIRED_FISHEYE_OFFSET_NS + int(round(k * 1e9 / UNPAIRED_FISHEYE_HZ))
            for k in range(case.frames)]
    n_depth = int(case.frames * UNPAIRED_DEPTH_HZ / UNPAIRED_FISHEYE_HZ)
    depth = [start + int(round(k * 1e9 / UNPAIRED_DEPTH_HZ)) for k in range(n_depth)]
    return depth, fish


@dataclass(frozen=True)
class CaseWorld:
    """The case's static scene, walk and gait, and its first stamp (time 0 of the walk)."""

    scene: Scene
    walk: Walk
    gait: Gait
    t0_ns: int

    def pose_at(self, stamp_ns: int) -> RigPose:
        return rig_pose(self.walk, self.gait, (stamp_ns - self.t0_ns) * 1e-9)


def build_world(case: Case) -> CaseWorld:
    """Rebuild the case's scene and motion from its seed (the same every time)."""
    scene, walk = case.build(np.random.default_rng([case.seed, 1]))
    gait = Gait.random(np.random.default_rng([case.seed, 2]))
    depth_stamps, fish_stamps = case_stamps(case)
    return CaseWorld(scene, walk, gait, min(depth_stamps + fish_stamps))


def generate(case: Case, rig: Rig, *, frames: int
             | None = None) -> Iterator[DepthSample | FisheyeSample]:
    """All samples of the case in stamp order (depth before fisheye on equal stamps)."""
    if frames is not None:
        case = replace(case, frames=frames)
    world = build_world(case)
    depth_stamps, fish_stamps = case_stamps(case)
    events = sorted([(s, 0) for s in depth_stamps] + [(s, 1) for s in fish_stamps])
    model = fisheye_model(rig.fisheye)
    walkable = truth.WalkableMap(world.scene)
    for stamp, kind in events:
        pose = world.pose_at(stamp)
        T_depth_footprint, T_world_footprint = truth.footprint_in_world(pose.T_world_depth)
        body = wearer_body(pose, trousers=P.WEARER_TROUSERS, shirt=P.WEARER_SHIRT)
        frame_scene = world.scene.with_solids(body)
        # Per-stamp generators keep each sample reproducible on its own.
        frame_rng = np.random.default_rng([case.seed, 3, kind, stamp - world.t0_ns])
        if kind == 0:
            depth = render_depth(frame_scene, pose.T_world_depth, rig, rng=frame_rng)
            yield DepthSample(stamp, depth.depth_units, pose.T_world_depth, T_depth_footprint)
            continue
        T_world_fisheye = fisheye_pose(pose.T_world_depth, rig.T_fisheye_depth)
        fish = render_fisheye(frame_scene, T_world_fisheye, rig, rng=frame_rng)
        shape = fish.valid.shape
        mask = truth.floor_mask(frame_scene, fish.hits, fish.pixels_vu, shape, walkable)
        doors = truth.doors_in_view(frame_scene, T_world_footprint, fish.origin, fish.rays_world,
                                    fish.hits)
        T_fisheye_footprint = invert_transform(T_world_fisheye) @ T_world_footprint
        # The wearer's own body hides floor they can walk on: free for the sectors, not in the
        # mask.
        hidden = truth.floor_behind_wearer(frame_scene, fish.hits, fish.origin, fish.rays_world,
                                           fish.pixels_vu, shape, walkable)
        grid = truth.free_grid(np.maximum(mask, hidden), model, T_fisheye_footprint)
        sectors = truth.sector_distances(grid)
        yield FisheyeSample(stamp, fish.bgr, mask, doors, sectors, T_world_fisheye,
                            T_world_footprint)
