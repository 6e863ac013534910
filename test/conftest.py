"""Test session set-up: isolate DDS traffic (localhost discovery, a domain id of our own)."""
from __future__ import annotations

import fcntl
import os
from pathlib import Path

_LOCKS: list = []


# Fast DDS on Linux: ids 0-101 are safe (ROS 2 Jazzy docs, "The ROS_DOMAIN_ID"; higher ones may
# collide with ephemeral ports). 0 is everyone's default, so sessions take 1-101.
FIRST_DOMAIN_ID, LAST_DOMAIN_ID = 1, 101
# Shared by every test session on the machine (not an output): the lock that makes an id ours.
LOCK_DIR = Path('/tmp')


def _claim_domain_id() -> int:
    """Lock a free ROS_DOMAIN_ID (1..101) for this session, so parallel sessions never cross."""
    count = LAST_DOMAIN_ID - FIRST_DOMAIN_ID + 1
    start = os.getpid() % count
    for i in range(count):
        domain = FIRST_DOMAIN_ID + (start + i) % count
        handle = open(LOCK_DIR / f'guidance_nodes_test_domain_{domain}.lock', 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _LOCKS.append(handle)   # held until the session's process exits
        return domain
    raise RuntimeError(f'no free ROS_DOMAIN_ID between {FIRST_DOMAIN_ID} and {LAST_DOMAIN_ID}')


os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
if 'GUIDANCE_TEST_DOMAIN_ID' not in os.environ:
    os.environ['GUIDANCE_TEST_DOMAIN_ID'] = str(_claim_domain_id())
os.environ['ROS_DOMAIN_ID'] = os.environ['GUIDANCE_TEST_DOMAIN_ID']

# The graph's Fast DDS profile, for nodes started by tests and for rclpy used inside tests.
from guidance_nodes.ros_support.transport import ensure_transport_profile  # noqa: E402

ensure_transport_profile()
