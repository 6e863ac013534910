# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-calibrate: the rig's extrinsics from a bag of straight edges, and how it is worn.

  guidance-calibrate BAG --out RIG.yaml [--from RIG.yaml] [--max-captures N]

Reads the bag's depth and fisheye captures (the rig looking at a scene with strong straight edges:
wall corners, box edges, door jambs), finds lines in both cameras, matches them through the
starting extrinsics (--from, else the bag's rig.yaml, else config/rig.yaml), solves the paper's
equations (1) and (2), measures the mount from the floor, and writes a new rig file. It prints a
progress bar, the residuals and the change against the starting extrinsics. It never writes over
its input or any existing file.

Exit status: 0 written; 1 an error (an existing --out, an unreadable bag or rig, lines too few or
degenerate: nothing is written); 2 usage.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import sys
import time
from typing import TextIO

from guidance_nodes import paths
from guidance_nodes.calibration.captures import capture_count
from guidance_nodes.calibration.captures import paired_frames
from guidance_nodes.calibration.mount import estimate_mount
from guidance_nodes.calibration.mount import floor_prior
from guidance_nodes.calibration.mount import MountEstimate
from guidance_nodes.calibration.pipeline import calibrate_extrinsics
from guidance_nodes.calibration.pipeline import CalibrationOptions
from guidance_nodes.calibration.pipeline import CalibrationResult
from guidance_nodes.calibration.pipeline import extract_capture
from guidance_nodes.calibration.rotations import log_so3
from guidance_nodes.errors import GuidanceError
from guidance_nodes.failure import Failure
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Rig
from guidance_nodes.rig import save_rig
from guidance_nodes.rig import with_extrinsics
from guidance_nodes.rig import with_mount
import numpy as np

PROG = 'guidance-calibrate'


class _Bar:
    """Captures done, as a bar redrawn in place (a line per capture when not on a terminal)."""

    def __init__(self, total: int, stream: TextIO) -> None:
        self.total, self.stream, self.done = max(total, 1), stream, 0
        self.start = time.monotonic()
        self.tty = hasattr(stream, 'isatty') and stream.isatty()

    def step(self, note: str) -> None:
        self.done += 1
        filled = 30 * min(self.done, self.total) // self.total
        text = (f'lines [{"#" * filled}{"-" * (30 - filled)}] {self.done}/{self.total} captures '
                f'{time.monotonic() - self.start:5.1f} s  {note}')
        self.stream.write(('\r' + text) if self.tty else text + '\n')
        self.stream.flush()

    def finish(self) -> None:
        if self.tty:
            self.stream.write('\n')
            self.stream.flush()


def refusal(out: Path, inputs: list[Path]) -> str:
    """Why --out must not be written ('' when it may)."""
    if any(out.resolve() == p.resolve() for p in inputs if p.exists()):
        return f'{out} is an input of this calibration; not writing over it (choose another --out)'
    if out.exists():
        return f'{out} exists already; not writing over it (choose another --out)'
    if not out.parent.is_dir():
        return f'the folder {out.parent} does not exist'
    return ''


def _extract(bag: Path, rig: Rig, max_captures: int, options: CalibrationOptions, stream: TextIO):
    """Lines and floor planes of the bag's captures, with the progress bar."""
    source, total = capture_count(bag, max_captures)
    bar = _Bar(total, stream)
    captures, floors = [], []
    for frames in paired_frames(source, rig.depth.depth_scale, max_captures=max_captures):
        lines, floor = extract_capture(frames, rig, floor_prior(rig.mount), options)
        captures.append(lines)
        if floor is not None:
            floors.append(floor)
        bar.step(f'{len(lines.depth)} depth lines, {len(lines.circles)} fisheye lines')
    bar.finish()
    return captures, floors


def _spread(counts: list[int]) -> str:
    return f'{min(counts)}-{max(counts)} (median {int(np.median(counts))})' if counts else 'none'


def report(result: CalibrationResult, start: Rig, mount: MountEstimate | Failure,
           captures) -> list[str]:
    """
    Return the lines printed after a calibration.

    They give the lines, matches, residuals, uncertainty, change and mount.
    """
    s = result.solution
    groups = len(np.unique(result.matches.correspondences.group_ids()))
    change_deg = np.degrees(log_so3(s.R @ start.R.T))
    dt_mm = (s.t - start.t) * 1e3
    lines = [
        (
            f'lines per capture: depth {_spread([len(c.depth) for c in captures])}, '
            f'fisheye {_spread([len(c.circles) for c in captures])}'),
        (
            f'matched: {groups} depth lines, {s.n_inliers} inliers ({groups - s.n_inliers} left'
            ' out as wrong matches)'),
        (
            f'residuals (inliers, RMS): rotation eq. (1) {s.rms(s.rotation_residuals_deg):.3f}'
            f' deg; translation eq. (2) {s.rms(s.translation_residuals_deg):.3f} deg ='
            f' {s.rms(s.translation_residuals_m) * 1e3:.1f} mm'),
        'uncertainty (1 sigma): rotation '
        + ' '.join(f'{a} {v:.3f}' for a, v in zip('xyz', s.rotation_sigma_deg))
        + ' deg; translation '
        + ' '.join(f'{a} {v:.1f}' for a, v in zip('xyz', s.translation_sigma_m * 1e3))
        + ' mm',
        f'change against the start: rotation {np.linalg.norm(change_deg):.2f} deg (about fisheye x'
        ' y z: '
        + ' '.join(f'{v:+.2f}' for v in change_deg)
        + f'), translation {np.linalg.norm(dt_mm):.1f} mm (x y z: '
        + ' '.join(f'{v:+.1f}' for v in dt_mm)
        + ')',
        (
            f'mount: {mount.describe()}' if isinstance(mount, MountEstimate)
            else f'mount: not measured ({mount.message})'),
        f'solver: {result.solve_s:.2f} s (matching and solving, {result.rounds} rounds)',
    ]
    return lines


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.strip().splitlines()[0])
    parser.add_argument('bag', type=Path,
                        help='rosbag2 folder of the rig looking at straight edges')
    parser.add_argument('--out', type=Path, required=True,
                        help='the new rig file (must not exist)')
    parser.add_argument(
        '--from', dest='start', type=Path, default=None,
        help="starting rig file (default: the bag's rig.yaml, else config/rig.yaml)")
    parser.add_argument('--max-captures', type=int, default=40,
                        help='captures used at most, spread over the bag')
    return parser


def calibrate(args: argparse.Namespace, stream: TextIO) -> int:
    """Run the calibration and write the rig; 0 or 1."""
    bag_rig = args.bag / 'rig.yaml'
    start_file = args.start or (bag_rig if bag_rig.is_file() else paths.default_rig_file())
    why = refusal(args.out, [start_file, bag_rig, args.bag])
    if why:
        print(f'{PROG}: {why}', file=sys.stderr)
        return 1
    rig = load_rig(start_file)
    print(f'{PROG}: {args.bag}, starting from {start_file}', file=stream)
    options = CalibrationOptions()
    captures, floors = _extract(args.bag, rig, args.max_captures, options, sys.stderr)
    if not captures:
        print(
            f'{PROG}: no capture of {args.bag} has a depth and a fisheye frame together; nothing'
            ' written', file=sys.stderr)
        return 1
    result = calibrate_extrinsics(captures, rig.R, rig.t, options)
    if isinstance(result, Failure):
        print(f'{PROG}: no calibration: {result.message}; nothing written', file=sys.stderr)
        return 1
    mount = estimate_mount(floors)
    for line in report(result, rig, mount, captures):
        print(line, file=stream)
    new = with_extrinsics(rig, result.solution.R, result.solution.t)
    if isinstance(mount, MountEstimate):
        new = with_mount(new, mount.mount)
    save_rig(new, args.out, exclusive=True)
    print(f'wrote {args.out}; replay with it: guidance-launch replay {args.bag} --rig {args.out}',
          file=stream)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.max_captures < 1:
        _parser().error('--max-captures must be at least 1')
    try:
        return calibrate(args, sys.stdout)
    except GuidanceError as err:
        print(f'{PROG}: {err}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
