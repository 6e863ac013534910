# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Replay every bundled bag (or those named) in lockstep through the whole graph; record outputs.

    .venv/bin/python benchmarks/record_bags.py OUT_DIR [CASE ...] [--bags DIR]
        [--param NODE.NAME:=VALUE ...]

OUT_DIR must not exist; it gets one recorded output bag per case. Two such folders made from
two versions of the code are compared with benchmarks/compare_recordings.py. --bags replays the
bags of another folder (default: the bundled bags/); --param sets a node parameter as
guidance-launch's --param does (door_detection.tracker.enabled:=false).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

from guidance_nodes import paths
from guidance_nodes.launcher.replay import ReplayJob
from guidance_nodes.launcher.replay import ReplayOptions
from guidance_nodes.launcher.replay import run_replay
from guidance_nodes.ros_support.dds_isolation import isolate_dds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('out', type=Path)
    parser.add_argument('cases', nargs='*', help='bag folder names (default: every bundled bag)')
    parser.add_argument('--bags', type=Path, default=None,
                        help='folder of bags (default: the bundled bags/)')
    parser.add_argument('--param', action='append', default=[],
                        help='NODE.NAME:=VALUE, a node parameter')
    args = parser.parse_args(argv)
    isolate_dds()   # another graph on this machine must not answer for ours
    bags = sorted(p.parent for p in (args.bags or paths.bags_dir()).glob('*/metadata.yaml')
                  if not args.cases or p.parent.name in args.cases)
    args.out.mkdir(parents=True)
    jobs = [ReplayJob(bag, args.out / bag.name) for bag in bags]
    options = ReplayOptions(lockstep=True, overrides=('speech.enabled:=false', *args.param),
                            log_dir=args.out / 'logs',
                            progress=False, answer_timeout_s=10.0)
    for job, stats in zip(jobs, run_replay(jobs, options)):
        print(f'{job.bag.name}: {stats.captures_in} captures, {stats.dropped} dropped')
    return 0


if __name__ == '__main__':
    sys.exit(main())
