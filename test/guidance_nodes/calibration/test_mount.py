# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The mount (height, pitch, roll) from floor planes, as the floor stage's prior states it."""
from __future__ import annotations

from calibration_fixtures import default_rig
from guidance_nodes.calibration.mount import capture_floor
from guidance_nodes.calibration.mount import estimate_mount
from guidance_nodes.calibration.mount import floor_prior
from guidance_nodes.calibration.mount import MountEstimate
from guidance_nodes.calibration.mount import plane_mount
from guidance_nodes.failure import Failure
from guidance_nodes.failure import Reason
from guidance_nodes.floor_plane import MountPrior
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.rig import Mount
from guidance_nodes.sim.depth_sensor import render_depth
from guidance_nodes.sim.motion import Gait
from guidance_nodes.sim.motion import rig_pose
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
from guidance_nodes.sim.scene import Scene
import numpy as np
import pytest


@pytest.mark.parametrize('pitch, roll', [(45.0, 0.0), (30.0, 5.0), (60.0, -8.0), (10.0, 20.0)])
def test_plane_mount_inverts_the_floor_stages_prior(pitch, roll):
    up = MountPrior(pitch_deg=pitch, roll_deg=roll).up_vector()
    height, p, r = plane_mount(FloorPlane(normal=up, offset=1.25))
    assert (height, p, r) == pytest.approx((1.25, pitch, roll), abs=1e-9)


def test_the_mount_is_the_median_over_captures_with_its_spread():
    planes = [FloorPlane(MountPrior(pitch_deg=45.0 + d, roll_deg=-d).up_vector(), 1.3 + 0.01 * d)
              for d in (-2.0, -1.0, 0.0, 1.0, 2.0, 25.0)]   # the last: one odd capture
    estimate = estimate_mount(planes)
    assert isinstance(estimate, MountEstimate) and estimate.captures == 6
    assert estimate.mount.height_m == pytest.approx(1.305, abs=1e-3)
    assert estimate.mount.pitch_deg == pytest.approx(45.5, abs=0.01)
    assert 0.5 < estimate.pitch_spread_deg < 3.0 and 0.005 < estimate.height_spread_m < 0.03
    assert 'pitch 45.5 deg' in estimate.describe()
    none = estimate_mount([])
    assert isinstance(none, Failure) and none.code == Reason.NO_FLOOR_PLANE


def test_a_low_rig_is_measured_from_its_depth_without_a_stated_mount():
    rig = default_rig()
    walk = Walk(((0.0, 0.0), (5.0, 0.0)), sway=0.0, height_m=0.9, pitch_deg=32.0)   # a wheelchair
    pose = rig_pose(walk, Gait.random(np.random.default_rng(0)), 0.0)
    light = Lighting((0.4, 0.4, 0.4), (Light('point', (1, 1, 1), 1.0),))
    frame = render_depth(Scene('floor', Material('grey', (0.5, 0.5, 0.5)), (), light),
                         pose.T_world_depth, rig,
                         rng=np.random.default_rng(1))
    depth_m = np.where(frame.depth_units > 0, frame.depth_units * rig.depth.depth_scale,
                       np.nan).astype(np.float32)
    plane = capture_floor(depth_m, depth_model(rig.depth), floor_prior(None))
    assert plane is not None
    height, pitch, roll = plane_mount(plane)
    assert height == pytest.approx(0.9, abs=0.01) and pitch == pytest.approx(32.0, abs=0.5)
    assert roll == pytest.approx(0.0, abs=0.5)
    # a stated mount narrows the search to near it: there, this floor is too far from it
    assert capture_floor(depth_m, depth_model(rig.depth), floor_prior(Mount(1.8, 70.0))) is None
