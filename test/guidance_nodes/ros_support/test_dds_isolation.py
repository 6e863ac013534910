# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Domain ids: a held id is never given to another claim; ids stay within 1..101."""
from __future__ import annotations

import subprocess
import sys

from guidance_nodes.ros_support.dds_isolation import claim_domain_id
from guidance_nodes.ros_support.dds_isolation import DOMAIN_IDS
import pytest


def test_another_process_gets_the_one_id_left_and_then_none(tmp_path):
    held = {claim_domain_id(lock_dir=tmp_path) for _ in range(len(DOMAIN_IDS) - 1)}
    assert len(held) == len(DOMAIN_IDS) - 1 and held <= set(DOMAIN_IDS)
    code = ('from pathlib import Path; from guidance_nodes.ros_support.dds_isolation import '
            f'claim_domain_id; print(claim_domain_id(lock_dir=Path({str(tmp_path)!r})))')
    other = int(subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                               check=True).stdout)
    assert {other} == set(DOMAIN_IDS) - held
    claim_domain_id(lock_dir=tmp_path)            # the last one, for this process
    with pytest.raises(RuntimeError, match='no free ROS_DOMAIN_ID'):
        claim_domain_id(lock_dir=tmp_path)
