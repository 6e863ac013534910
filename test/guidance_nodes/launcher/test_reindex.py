# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-launch reindex.

A recording killed with SIGKILL opens again with all but its last second.
"""
from __future__ import annotations

from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_reading import messages
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.record import COMMIT_EVERY_S
from launcher_fixtures import child_env
from launcher_fixtures import launcher_cmd
import pytest

HERE = Path(__file__).resolve().parent


def _record_until_killed(out: Path, seconds: float) -> list[tuple[int, int]]:
    """
    Run a recorder until it is SIGKILLed after `seconds`.

    Returns (message number, unix ns when handed to the recorder) per message.
    """
    proc = subprocess.Popen([sys.executable, str(HERE / 'recorder_peer.py'), str(out)],
                            stdout=subprocess.PIPE,
                            text=True, env=child_env())
    wrote = []
    started = time.monotonic()
    for line in proc.stdout:
        n, stamp = line.split()[1:]
        wrote.append((int(n), int(stamp)))
        if time.monotonic() - started >= seconds:
            break
    killed_ns = time.time_ns()
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    proc.stdout.close()
    return [w for w in wrote if w[1] <= killed_ns]


def test_a_recording_killed_with_sigkill_is_reindexed_losing_at_most_its_last_second(tmp_path):
    out = tmp_path / 'walk'
    wrote = _record_until_killed(out, 3.5)
    assert not (out / 'metadata.yaml').exists()
    before = {p.name: p.stat().st_size for p in out.iterdir()}
    with pytest.raises(BagError, match='guidance-launch reindex'):
        bag_info(out)                                        # what replay says: the way back
    result = subprocess.run(launcher_cmd('reindex', str(out)), capture_output=True, text=True,
                            timeout=60,
                            env=child_env())
    assert result.returncode == 0 and 'metadata.yaml written' in result.stderr, result.stderr
    # Nothing removed but sqlite's own journal of the unfinished write, which it rolled back.
    assert {n for n in before if not n.endswith('-journal')} <= {p.name for p in out.iterdir()}
    numbers = [int(m.msg.data.split()[0]) for m in messages(out)]
    assert numbers == list(range(len(numbers)))               # every message, in order, intact
    last_ns = wrote[-1][1]
    kept_until = max(ns for n, ns in wrote if n == numbers[-1])
    assert last_ns - kept_until <= (COMMIT_EVERY_S + 0.5) * 1e9, (len(numbers), len(wrote))
    again = subprocess.run(launcher_cmd('reindex', str(out)), capture_output=True, text=True,
                           timeout=60,
                           env=child_env())
    assert again.returncode == 1 and 'nothing to reindex' in again.stderr    # never overwritten


def test_a_cut_off_mcap_without_metadata_is_reindexed_and_replays_its_readable_part(tmp_path):
    bag = tmp_path / 'cut'
    shutil.copytree(paths.bags_dir() / 'indoor4_dim', bag)
    (bag / 'metadata.yaml').unlink()
    mcap = next(bag.glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[:mcap.stat().st_size // 2])
    result = subprocess.run(launcher_cmd('reindex', str(bag)), capture_output=True, text=True,
                            timeout=60,
                            env=child_env())
    assert (
        result.returncode == 0
        and 'the readable part ends where the file ends inside a record' in result.stderr)
    source = BagSource(bag)
    captures = [c for c in source.captures() if c.has_fisheye]
    assert 4 <= len(captures) < 10 and 'record by record' in source.damage
    assert all(any(m.topic == topics.DEPTH_IMAGE for m in c.messages) for c in captures)
