# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Two nodes in separate processes exchange images and a cloud over DDS; the arrays arrive bit-exact.

An Image (bgr8, 16UC1) and a PointCloud2, through msg_adapters.
"""
from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

import dds_peers
import numpy as np

PEERS = Path(__file__).with_name('dds_peers.py')


def run_pair(tmp_path: Path, seed: int) -> Path:
    out = tmp_path / 'received.npz'
    env = dict(os.environ)
    receiver = subprocess.Popen([sys.executable, str(PEERS), 'receive', '--seed', str(seed),
                                 '--out', str(out)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    sender = subprocess.Popen([sys.executable, str(PEERS), 'send', '--seed', str(seed)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        limit_s = dds_peers.TIMEOUT_S + 20
        send_out, send_err = sender.communicate(timeout=limit_s)
        recv_out, recv_err = receiver.communicate(timeout=limit_s)
        assert receiver.returncode == 0, f'receiver failed ({receiver.returncode}): {recv_err}'
        assert sender.returncode == 0, f'sender failed ({sender.returncode}): {send_err}'
        assert 'acknowledged' in send_out and 'done' in recv_out
    finally:
        for proc in (sender, receiver):
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
    return out


def test_arrays_arrive_bit_exact(tmp_path):
    seed = 20240611
    expected = dds_peers.payload(seed)
    with np.load(run_pair(tmp_path, seed)) as got:
        for name in ('colour', 'depth', 'points', 'intensity'):
            assert got[name].dtype == expected[name].dtype, name
            assert got[name].shape == expected[name].shape, name
            assert got[name].tobytes() == expected[name].tobytes(), f'{name} differs'
        assert got['stamps'].tolist() == [dds_peers.STAMP_NS] * 3
        assert got['frames'].tolist() == ['fisheye_optical_frame', 'camera_depth_optical_frame',
                                          'camera_depth_optical_frame']
        assert got['encodings'].tolist() == ['bgr8', '16UC1']
