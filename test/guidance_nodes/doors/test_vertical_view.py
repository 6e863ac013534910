# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The vertical-preserving view.

world-vertical lines are its columns; its tables are reused while the floor plane turns less than
rebuild_tilt_deg.
"""
from __future__ import annotations

import math

from door_scenes import chest_plane
from door_scenes import PLANE
from door_scenes import RIG
from guidance_nodes.doors.options import ViewSpec
from guidance_nodes.doors.vertical_view import build_view
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.doors.vertical_view import ViewCache
from guidance_nodes.geometry.camera_models import fisheye_model
import numpy as np


def test_world_vertical_lines_are_view_columns():
    """Points of a 3-D vertical line project, through the view's tables, onto one column."""
    model = fisheye_model(RIG.fisheye)
    T = view_transform(PLANE, RIG.T_fisheye_depth)
    view = build_view(model, T)
    for x, y in ((2.0, 0.5), (1.0, 1.8), (3.0, -2.0)):
        points = np.array([[x, y, z] for z in np.linspace(0.0, 2.0, 9)])
        pix = view.pixel_of_points(points)
        assert np.ptp(pix[:, 0]) < 1e-9                        # one column, exactly
        # and the fisheye pixel the table holds there is where the model projects the point
        p_fisheye = (points - T[:3, 3]) @ T[:3, :3]            # footprint -> fisheye frame
        uv, ok = model.project(p_fisheye)
        cols, rows = np.round(pix[:, 0]).astype(int), np.round(pix[:, 1]).astype(int)
        inside = (
            ok & (rows >= 0) & (rows < view.spec.height_px) & view.valid[rows.clip(0, 479), cols]
        )
        assert inside.sum() >= 5
        table = np.stack([view.map_u[rows[inside], cols[inside]],
                          view.map_v[rows[inside], cols[inside]]], 1)
        # rounding to the view's pixel grid moves by at most half a view pixel (0.125 deg)
        assert np.abs(table - uv[inside]).max() < 1.5


def test_the_cache_rebuilds_only_beyond_rebuild_tilt_deg():
    model = fisheye_model(RIG.fisheye)
    poses = [view_transform(chest_plane(pitch_deg=p),
                            RIG.T_fisheye_depth) for p in (45.0, 45.4, 46.0)]
    cache = ViewCache()
    views = [cache.get(model, T) for T in poses]
    assert cache.builds == 2                                   # 0.4 deg: reused; 1.0 deg: rebuilt
    assert views[1].map_u is views[0].map_u and views[2].map_u is not views[0].map_u
    lenient = ViewCache(spec=ViewSpec(rebuild_tilt_deg=1.5))
    for T in poses:
        lenient.get(model, T)
    assert lenient.builds == 1
    # the new position, the old tables
    assert math.isclose(views[1].camera_height_m, poses[1][2, 3])
