# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Keep a process's DDS traffic to itself.

Localhost discovery and a ROS_DOMAIN_ID nobody else holds.

Tests, benchmarks and recordings that start a graph of their own call isolate_dds() before
rclpy.init (and before starting node processes, which inherit the environment): two of them
running at once on one machine then never see each other's topics.
"""
from __future__ import annotations

import fcntl
import os
from pathlib import Path
import tempfile
from typing import IO

# Jazzy's documentation calls 0-101 safe on Linux (0 is everyone's default)
DOMAIN_IDS = range(1, 102)
_held: list[IO] = []          # locks held until the process exits


def claim_domain_id(*, lock_dir: Path | None = None) -> int:
    """Lock a ROS_DOMAIN_ID no other process of this machine holds (flock on a file per id)."""
    folder = lock_dir or Path(tempfile.gettempdir())
    ids = list(DOMAIN_IDS)
    start = os.getpid() % len(ids)
    for i in range(len(ids)):
        domain = ids[(start + i) % len(ids)]
        handle = open(folder / f'guidance_nodes_domain_{domain}.lock', 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held.append(handle)
        return domain
    raise RuntimeError(f'no free ROS_DOMAIN_ID in {DOMAIN_IDS.start}..{DOMAIN_IDS.stop - 1}')


def isolate_dds() -> int:
    """Localhost discovery and a domain id of our own in os.environ; returns the id."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    domain = claim_domain_id()
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    return domain


__all__ = ['DOMAIN_IDS', 'claim_domain_id', 'isolate_dds']
