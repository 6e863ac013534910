# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only node run through runner.run_node: parameters, health, start-up failure on demand.

    python runner_peer.py --ros-args [-p fail_at_start:=true] [--params-file FILE]

Prints `PARAMS {json}` once the parameters are declared; counts a frame every period_s and
rejects every third one with a fixed reason, so /diagnostics shows rates, latency and WARN.
"""
from __future__ import annotations

import json
from pathlib import Path
import sys

from rclpy.node import Node

sys.path.insert(0, str(Path(__file__).resolve().parents[3]))   # the repository, for a bare run

from guidance_nodes.errors import GuidanceError  # noqa: E402, I100  (the repo, after sys.path)
from guidance_nodes.ros_support.diagnostics import NodeHealth  # noqa: E402
from guidance_nodes.ros_support.parameters import declare_parameters  # noqa: E402
from guidance_nodes.ros_support.parameters import ParamSpec  # noqa: E402
from guidance_nodes.ros_support.runner import run_node  # noqa: E402
from msg_adapters import MessageError  # noqa: E402

REJECT_REASON = 'depth image 320x240 does not match the rig (640x480)'

PARAMS = (
    ParamSpec('period_s', 0.05, 'seconds between simulated frames'),
    ParamSpec('latency_s', 0.012, 'latency reported per frame'),
    ParamSpec('label', 'default label', 'free text'),
    ParamSpec('thresholds', [0.5, 1.0], 'a float list'), ParamSpec('max_count', 7, 'an integer'),
    ParamSpec('fail_at_start', False, 'raise a GuidanceError in the constructor'),
    ParamSpec('frame_id', 'fixed_frame', 'read-only text', read_only=True),
    ParamSpec('raise_in_callback', False, 'let a MessageError escape the first frame callback'),)


class RunnerPeer(Node):
    NODE_NAME = 'runner_peer'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.params = declare_parameters(self, PARAMS)
        if self.params.fail_at_start:
            raise GuidanceError('the rig file /nonexistent/rig.yaml cannot be read')
        print('PARAMS ' + json.dumps(vars(self.params)), flush=True)
        self.health = NodeHealth(self, 'peer', period_s=0.3)
        self.health.set_status('ok', 'simulating frames')
        self._count = 0
        self.create_timer(self.params.period_s, self._frame)

    def _frame(self) -> None:
        self._count += 1
        self.health.frame_in()
        if self.params.raise_in_callback and self._count == 1:
            raise MessageError(
                'image 5x4 bgr8: data has 59 bytes, expected step x height = 15 x 4 = 60'
            )
        if self._count % 3 == 0:
            self.health.reject(REJECT_REASON)
        else:
            self.health.frame_out(self.params.latency_s)


def main(args=None) -> int:
    return run_node(RunnerPeer, args)


if __name__ == '__main__':
    sys.exit(main())
