"""Test session set-up: isolate DDS traffic (localhost discovery, a domain id of our own)."""
from __future__ import annotations

import fcntl
import os
from pathlib import Path

_LOCKS: list = []


def _claim_domain_id() -> int:
    """Lock a free ROS_DOMAIN_ID (1..200) for this session, so parallel sessions never cross."""
    start = os.getpid() % 200
    for i in range(200):
        domain = 1 + (start + i) % 200
        handle = open(Path('/tmp') / f'guidance_nodes_test_domain_{domain}.lock', 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _LOCKS.append(handle)   # held until the session's process exits
        return domain
    raise RuntimeError('no free ROS_DOMAIN_ID between 1 and 200')


os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
if 'GUIDANCE_TEST_DOMAIN_ID' not in os.environ:
    os.environ['GUIDANCE_TEST_DOMAIN_ID'] = str(_claim_domain_id())
os.environ['ROS_DOMAIN_ID'] = os.environ['GUIDANCE_TEST_DOMAIN_ID']

# The graph's Fast DDS profile, for nodes started by tests and for rclpy used inside tests.
from guidance_nodes.ros_support.transport import ensure_transport_profile  # noqa: E402

ensure_transport_profile()
