# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Fixtures of stage 2's tests.

The default rig, the rendered room, an expander with the default options.
"""
from __future__ import annotations

from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Rig
import pytest
from rendered_room import render
from rendered_room import Rendered
from rendered_room import room_scene


@pytest.fixture(scope='module')
def rig() -> Rig:
    return load_rig(default_rig_file())


@pytest.fixture(scope='module')
def room(rig) -> Rendered:
    return render(rig, room_scene())


@pytest.fixture(scope='module')
def expander(rig) -> FloorExpander:
    return FloorExpander(rig)
