# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Options of stage 1 (floor_plane).

The mount prior, the plane search and classification, the tracker, drops.

The one source of their defaults, descriptions and ranges (guidance_nodes.options); the
floor_plane node declares them as its parameters `mount.*`, `plane.*`, `tracker.*` and `drops.*`.
"""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import replace
import math

from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import group
from guidance_nodes.options import option
from guidance_nodes.rig import Mount
import numpy as np


@dataclass(frozen=True)
class MountPrior:
    """
    Where the floor is expected: the camera's pitch (down) and roll, and plausible heights.

    These are the prior without a stated mount: any wear from a wheelchair to a tall adult (a
    camera 0.5-2.0 m up). A rig file's mount section narrows it (for_mount): its pitch and roll,
    and heights within height_margin_m of its height.
    """

    pitch_deg: float = option(
        45.0, 'expected pitch of the depth optical axis below the horizontal (deg)', low=-90.0,
        high=90.0)
    roll_deg: float = option(0.0, 'expected roll of the depth camera about its optical axis (deg)',
                             low=-180.0, high=180.0)
    tolerance_deg: float = option(
        25.0, 'largest angle between the floor normal and the expected up (deg)', low=0.0,
        high=90.0)
    min_height_m: float = option(0.5, 'lowest plausible camera height above the floor (m)',
                                 low=0.0, high=5.0)
    max_height_m: float = option(2.0, 'highest plausible camera height above the floor (m)',
                                 low=0.0, high=5.0)
    from_rig: bool = option(
        True, "take pitch, roll and height from the rig file's mount section when it has "
        'one (then pitch_deg, roll_deg, min/max_height_m apply only without it)')
    height_margin_m: float = option(
        0.4, "... plausible heights within this of the mount's (m): sway, a wearer who sits down",
        low=0.0, high=3.0)

    def __post_init__(self) -> None:
        if self.min_height_m > self.max_height_m:
            raise GuidanceError(
                f'mount min_height_m ({self.min_height_m}) must not exceed max_height_m '
                f'({self.max_height_m})')

    def for_mount(self, mount: Mount | None) -> MountPrior:
        """
        Return the prior for a rig worn as its mount says.

        This one without a mount, or with from_rig off.
        """
        if mount is None or not self.from_rig:
            return self
        return replace(self, pitch_deg=mount.pitch_deg, roll_deg=mount.roll_deg,
                       min_height_m=max(mount.height_m - self.height_margin_m, 0.0),
                       max_height_m=mount.height_m + self.height_margin_m)

    def up_vector(self) -> np.ndarray:
        """
        Return the expected up direction (unit) in the camera's optical frame.

        x right, y down, z forward.
        """
        p, r = math.radians(self.pitch_deg), math.radians(self.roll_deg)
        level = np.array([0.0, -math.cos(p), -math.sin(p)])
        # Roll turns the up vector about the optical axis (+z).
        c, s = math.cos(r), math.sin(r)
        return np.array([c * level[0] - s * level[1], s * level[0] + c * level[1], level[2]])


@dataclass(frozen=True)
class PlaneOptions:
    """Tuning of the plane search (RANSAC) and of the per-pixel classification."""

    stride_px: int = option(4, 'depth pixels sampled for the plane search: every n-th', low=1,
                            high=32)
    hypotheses: int = option(300, 'RANSAC plane hypotheses per frame', low=1, high=10000)
    finalists: int = option(12, 'best hypotheses re-scored on score_points points', low=1,
                            high=1000)
    sample_radius_px: int = option(
        80, "a hypothesis' 2nd and 3rd point are drawn this close to its 1st (px)", low=1,
        high=1000)
    score_points: int = option(3000, 'points the finalists are scored on', low=10, high=100000)
    inlier_threshold_m: float = option(0.03, 'distance of a search inlier to its plane (m)',
                                       low=0.001, high=0.5)
    below_margin_m: float = option(0.10, 'a point this far under a plane counts against it (m)',
                                   low=0.0, high=2.0)
    below_weight: float = option(2.0, 'score = inliers - below_weight * points below the plane',
                                 low=0.0,
                                 high=100.0)
    min_inlier_points: int = option(150, 'sampled inliers a floor needs', low=3, high=100000)
    min_floor_area_m2: float = option(0.15, 'floor area its inliers must cover (m^2)', low=0.0,
                                      high=100.0)
    refine_iterations: int = option(2, 'least-squares re-fits of the winner on its inliers', low=0,
                                    high=20)
    search_every_n_frames: int = option(
        3, 'full search every n-th frame; between, the tracked plane is '
        're-fitted (1: search every frame)', low=1, high=100)
    # The per-pixel floor test |height| <= a + b z^2: depth noise grows with the square of the
    # range.
    mask_threshold_m: float = option(
        0.03, 'floor mask: |height| <= mask_threshold_m + mask_threshold_per_m2 * z^2 (m)',
        low=0.0, high=0.5)
    mask_threshold_per_m2: float = option(0.0025,
                                          '... the growth of that band with the range z (1/m)',
                                          low=0.0, high=0.1)
    obstacle_min_height_m: float = option(0.05,
                                          'obstacle points start this high above the floor (m)',
                                          low=0.0, high=3.0)
    obstacle_max_height_m: float = option(
        2.0, '... and end this high: what blocks a walking person (m)', low=0.0, high=5.0
    )
    cloud_stride_px: int = option(2, 'published obstacle points: every n-th pixel', low=1, high=32)
    floor_cloud_stride_px: int = option(
        4,
        'published floor points: every n-th pixel (~18k a frame; nothing in the graph reads them)',
        low=1, high=32)
    min_range_m: float = option(0.5, "depth nearer than this is invalid (the node takes the rig's "
                                     'depth.min_range)', low=0.0)
    max_range_m: float = option(4.0,
                                "depth further than this is invalid (the node takes the rig's "
                                'depth.max_range)', low=0.0)


RIG_RANGES = ('plane.min_range_m', 'plane.max_range_m')   # FloorOptions leaves taken from the rig


@dataclass(frozen=True)
class TrackerOptions:
    """Smoothing of the plane over frames and the rejection of implausible jumps."""

    max_jump_deg: float = option(10.0,
                                 'a plane tilting more than this between frames is a jump (deg)',
                                 low=0.0, high=90.0)
    max_jump_m: float = option(0.15, 'a plane moving more than this between frames is a jump (m)',
                               low=0.0, high=5.0)
    hold_s: float = option(0.5, 'how long the last good plane may stand in for a missing one (s)',
                           low=0.0, high=60.0)
    smoothing_time_s: float = option(
        0.03, 'time constant of the plane blending: frames 33 ms apart blend '
        '2:1, 0.3 s apart the new one wins (s; 0: no smoothing)', low=0.0, high=10.0)
    confirm_frames: int = option(3, 'consecutive agreeing frames that confirm a jump', low=1,
                                 high=100)


@dataclass(frozen=True)
class DropOptions:
    """
    Where the floor drops away (floor_drops.find_drops).

    Returns below the plane past an edge.
    """

    enabled: bool = option(True,
                           'look for drop edges (stairs down, kerbs, platform edges) in depth')
    stride_px: int = option(4, 'depth pixels looked at: every n-th', low=1, high=32)
    below_min_m: float = option(
        0.08, 'a return this far below the floor plane (plus below_per_m2 * z^2) '
        'is a view past an edge (m)', low=0.01, high=2.0)
    below_per_m2: float = option(0.004, '... the growth of that margin with the depth z (1/m)',
                                 low=0.0, high=0.1)
    reach_m: float = option(
        8.0, "returns up to this depth count as evidence, past the rig's max_range: a ray "
        'that went on far past where the floor would be (m)', low=0.5, high=50.0)
    min_returns: int = option(3,
                              'returns from below that make an edge in one bearing bin (0.5 deg)',
                              low=1,
                              high=1000)
    min_width_deg: float = option(2.0, 'an edge must span this many degrees of bearing', low=0.5,
                                  high=90.0)
    floor_band_m: float = option(
        0.05, 'floor inliers (for where the floor ends) lie this close to the plane (m)',
        low=0.005, high=0.5)
    gap_m: float = option(
        0.3, 'the edge is the last floor inlier before the first crossing, at most this '
        'much nearer (m)', low=0.0, high=5.0)
    line_rms_m: float = option(
        0.06, 'a seen edge this straight (RMS off its line) is extended along it (m)', low=0.0,
        high=1.0)
    extend_max_m: float = option(20.0,
                                 'the extended edge reaches this far at most (m; 0: not extended)',
                                 low=0.0, high=100.0)


@dataclass(frozen=True)
class FloorOptions:
    """Everything stage 1 is tuned by."""

    mount: MountPrior = group(MountPrior)
    plane: PlaneOptions = group(PlaneOptions)
    tracker: TrackerOptions = group(TrackerOptions)
    drops: DropOptions = group(DropOptions)


__all__ = ['DropOptions', 'FloorOptions', 'MountPrior', 'PlaneOptions', 'RIG_RANGES',
           'TrackerOptions']
