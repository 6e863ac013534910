# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the door tests: the rendered room with two doors, and where pictures go."""
from __future__ import annotations

from door_scenes import doors_scene
from door_scenes import PLANE
from door_scenes import render
from door_scenes import RIG
import pytest


@pytest.fixture(scope='module')
def doors_render():
    scene, truth = doors_scene()
    img, mask = render(scene, RIG, PLANE)
    return img, mask, truth


@pytest.fixture(scope='session')
def pictures(tmp_path_factory):
    """Folder for the vertical views the tests draw (look at them after a run)."""
    return tmp_path_factory.mktemp('door_pictures')
