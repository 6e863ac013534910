"""Fixtures of stage 2's tests: the default rig, the rendered room, an expander with the default options."""
from __future__ import annotations

import pytest
from rendered_room import Rendered, render, room_scene

from guidance_nodes.floor_expansion.expander import FloorExpander
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import Rig, load_rig


@pytest.fixture(scope='module')
def rig() -> Rig:
    return load_rig(default_rig_file())


@pytest.fixture(scope='module')
def room(rig) -> Rendered:
    return render(rig, room_scene())


@pytest.fixture(scope='module')
def expander(rig) -> FloorExpander:
    return FloorExpander(rig)
