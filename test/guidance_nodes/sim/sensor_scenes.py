# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Small scenes for the simulated sensors' tests (their rig fixture is in conftest.py)."""
from guidance_nodes.sim.motion import Gait
from guidance_nodes.sim.motion import rig_pose
from guidance_nodes.sim.motion import Walk
from guidance_nodes.sim.scene import Light
from guidance_nodes.sim.scene import Lighting
from guidance_nodes.sim.scene import Material
import numpy as np

GREY = Material('grey', (0.4, 0.4, 0.4), 'paint')
BLACK = Material('black', (0.02, 0.02, 0.02), 'plain', ir_albedo=0.02)
LIGHT = Lighting((0.3, 0.3, 0.3), (Light('point', (1, 1, 1), 1.0, position=(2.0, 0.0, 2.5)),))


def walk_pose():
    """Return the rig 1.3 m up, pitched 45 deg, at the start of a straight walk along x."""
    return rig_pose(Walk(((0.0, 0.0), (5.0, 0.0)), sway=0.0),
                    Gait.random(np.random.default_rng(0)), 0.0)
