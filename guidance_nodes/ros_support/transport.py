# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The graph's Fast DDS transport profile (config/fastdds.xml): large shared-memory segments.

Without it, a 1280x960 bgr8 image (3.7 MB) exceeds Fast DDS's default 512 KB shared-memory
segment and goes over fragmented UDP, where a lost fragment waits for a heartbeat to be resent.
"""
from __future__ import annotations

from collections.abc import MutableMapping
import os

from guidance_nodes.paths import config_dir

PROFILE_VARIABLES = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')


def ensure_transport_profile(environ: MutableMapping[str, str] = os.environ) -> str | None:
    """
    Point Fast DDS at config/fastdds.xml unless the user chose a profile.

    Returns the file used.
    """
    for name in PROFILE_VARIABLES:
        if environ.get(name):
            return environ[name]
    profile = config_dir() / 'fastdds.xml'
    if not profile.is_file():
        return None
    for name in PROFILE_VARIABLES:
        environ[name] = str(profile)
    return str(profile)
