# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the simulated sensors' tests: the default rig."""
from guidance_nodes.paths import default_rig_file
from guidance_nodes.rig import load_rig
import pytest


@pytest.fixture(scope='module')
def rig():
    return load_rig(default_rig_file())
