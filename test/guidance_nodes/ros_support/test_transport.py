# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The Fast DDS profile is found, respected when the user set one, and parses as XML."""
from __future__ import annotations

import xml.etree.ElementTree as ET

from guidance_nodes.paths import config_dir
from guidance_nodes.ros_support.transport import ensure_transport_profile
from guidance_nodes.ros_support.transport import PROFILE_VARIABLES


def test_sets_the_bundled_profile_when_none_is_set():
    env: dict[str, str] = {}
    used = ensure_transport_profile(env)
    assert used == str(config_dir() / 'fastdds.xml')
    assert all(env[name] == used for name in PROFILE_VARIABLES)


def test_keeps_a_profile_the_user_chose():
    env = {'FASTRTPS_DEFAULT_PROFILES_FILE': '/etc/my_dds.xml'}
    assert ensure_transport_profile(env) == '/etc/my_dds.xml'
    assert 'FASTDDS_DEFAULT_PROFILES_FILE' not in env


def test_profile_has_a_large_shared_memory_segment():
    ns = {'f': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}
    root = ET.parse(config_dir() / 'fastdds.xml').getroot()
    shm = [d for d in root.iterfind('.//f:transport_descriptor',
                                    ns) if d.findtext('f:type', None, ns) == 'SHM']
    assert shm and int(shm[0].findtext('f:segment_size', None, ns)) >= 4 * 1280 * 960 * 3
