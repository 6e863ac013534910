# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The wearer's walk: rig poses along a path with body sway, deterministic per seed.

The body frame has x forward, y left, z up; the rig is turned by yaw (heading + sway), pitched
down by pitch (about the body's y axis) and rolled about its x axis. The depth camera's optical
frame (x right, y down, z forward) sits on the body at the rig's height.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from guidance_nodes.geometry.floor_frame import invert_transform
from guidance_nodes.sim.scene import Cylinder
from guidance_nodes.sim.scene import Material
import numpy as np

# Optical axes in the body frame: x_cam = -y_body, y_cam = -z_body, z_cam = x_body.
_R_BODY_CAM = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
STEP_LENGTH_M = 0.7


@dataclass(frozen=True)
class Walk:
    """A path (waypoints in the world xy plane) walked at a steady speed with sway."""

    waypoints: tuple[tuple[float, float], ...]
    speed_mps: float = 1.0
    height_m: float = 1.3
    pitch_deg: float = 45.0
    sway: float = 1.0              # 0 = a rigid dolly, 1 = a normal gait
    start_m: float = 0.0           # distance along the path at t = 0


@dataclass(frozen=True)
class Gait:
    """Random phases and amplitudes of one wearer's sway (from the case seed)."""

    phases: tuple[float, ...]
    bob_m: float
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    drift_pitch_deg: float
    lateral_m: float

    @staticmethod
    def random(rng: np.random.Generator) -> 'Gait':
        return Gait(phases=tuple(rng.uniform(0, 2 * math.pi, 8)),
                    bob_m=rng.uniform(0.015, 0.03), roll_deg=rng.uniform(1.5, 3.0),
                    pitch_deg=rng.uniform(1.0, 2.5), yaw_deg=rng.uniform(1.0, 3.0),
                    drift_pitch_deg=rng.uniform(1.0, 3.0), lateral_m=rng.uniform(0.01, 0.03))


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def path_point(walk: Walk, along_m: float) -> tuple[np.ndarray, float]:
    """Position and heading (rad) at along_m on the path; the heading is smoothed over corners."""
    pts = np.asarray(walk.waypoints, float)
    seg = np.diff(pts, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])

    def at(s: float) -> np.ndarray:
        s = float(np.clip(s, 0, cum[-1]))
        i = min(int(np.searchsorted(cum, s, side='right')) - 1, len(seg) - 1)
        return pts[i] + seg[i] * ((s - cum[i]) / lengths[i])

    p = at(along_m)
    ahead, behind = at(along_m + 0.6), at(along_m - 0.6)
    if np.linalg.norm(ahead - behind) < 1e-9:
        ahead, behind = pts[-1], pts[-2]
    heading = math.atan2(ahead[1] - behind[1], ahead[0] - behind[0])
    return p, heading


@dataclass(frozen=True)
class RigPose:
    T_world_depth: np.ndarray
    stride_phase: float            # rad, for the wearer's legs
    heading_rad: float
    foot_xy: np.ndarray            # the body's position on the floor


def rig_pose(walk: Walk, gait: Gait, t_s: float) -> RigPose:
    """Return the depth camera's pose in the world at time t_s (T_world_depth, 4x4)."""
    along = walk.start_m + walk.speed_mps * t_s
    p, heading = path_point(walk, along)
    step_hz = walk.speed_mps / STEP_LENGTH_M
    ph = gait.phases
    w = walk.sway
    step = 2 * math.pi * step_hz * t_s           # one cycle per step
    stride = 0.5 * step                          # one cycle per left-right pair
    height = walk.height_m + w * gait.bob_m * math.cos(step + ph[0])
    pitch = math.radians(walk.pitch_deg + w * (gait.pitch_deg * math.sin(step + ph[1])
                                               + gait.drift_pitch_deg
                                               * math.sin(0.9 * t_s + ph[2])))
    roll = math.radians(w * (gait.roll_deg * math.sin(stride + ph[3]) + 0.8
                             * math.sin(0.7 * t_s + ph[4])))
    yaw = heading + math.radians(w * (gait.yaw_deg * math.sin(stride + ph[5]) + 1.0
                                      * math.sin(0.5 * t_s + ph[6])))
    left = np.array([-math.sin(heading), math.cos(heading)])
    foot = p + left * w * gait.lateral_m * math.sin(stride + ph[7])
    R_world_body = _rot_z(yaw) @ _rot_y(pitch) @ _rot_x(roll)
    T = np.eye(4)
    T[:3, :3] = R_world_body @ _R_BODY_CAM
    T[:3, 3] = [foot[0], foot[1], height]
    return RigPose(T_world_depth=T, stride_phase=stride, heading_rad=heading, foot_xy=foot)


def fisheye_pose(T_world_depth: np.ndarray, T_fisheye_depth: np.ndarray) -> np.ndarray:
    """T_world_fisheye from the depth pose and the rig extrinsics (p_fisheye = R p_depth + t)."""
    return T_world_depth @ invert_transform(T_fisheye_depth)


def wearer_body(pose: RigPose, *, trousers: Material, shirt: Material) -> tuple[Cylinder, ...]:
    """Build the wearer's legs and torso, seen by the fisheye at the bottom of its image circle."""
    h = pose.heading_rad
    fwd = np.array([math.cos(h), math.sin(h)])
    left = np.array([-math.sin(h), math.cos(h)])
    cam_z = pose.T_world_depth[2, 3]
    # The rig stands about 6 cm off the chest; hips and legs are under the torso's centre.
    hip = pose.foot_xy - fwd * 0.2
    swing = 0.2 * math.sin(pose.stride_phase)
    parts = []
    for side, phase in ((1, 1.0), (-1, -1.0)):
        c = hip + left * side * 0.09 + fwd * phase * swing
        parts.append(Cylinder((float(c[0]), float(c[1])), 0.065, 0.0, cam_z - 0.47, trousers,
                              'wearer'))
    torso = pose.foot_xy - fwd * 0.2
    parts.append(Cylinder((float(torso[0]), float(torso[1])), 0.14, cam_z - 0.5, cam_z + 0.2,
                          shirt, 'wearer'))
    return tuple(parts)
