# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-sim: list the simulated cases, generate one or all as rosbag2 folders with previews.

  guidance-sim list guidance-sim generate CASE --out DIR          # DIR/CASE/ (metadata.yaml,
  .mcap, rig.yaml, preview.png) guidance-sim generate --all --out bags/ options: --frames N,
  --unpaired (30 Hz depth, 15 Hz fisheye), --rig FILE, --no-preview

Exit status: 0 done, 1 an error (existing output folder, bad rig), 2 usage.
"""
from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
import sys
import time

import cv2
from guidance_nodes import paths
from guidance_nodes.errors import GuidanceError
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Mount
from guidance_nodes.rig import with_extrinsics
from guidance_nodes.rig import with_mount
from guidance_nodes.sim.bag_writer import rendered_extrinsics_data
from guidance_nodes.sim.bag_writer import write_bag
from guidance_nodes.sim.cases import Case
from guidance_nodes.sim.cases import CASES
from guidance_nodes.sim.cases import get_case
from guidance_nodes.sim.generate import build_world
from guidance_nodes.sim.generate import case_stamps
from guidance_nodes.sim.generate import DepthSample
from guidance_nodes.sim.generate import FisheyeSample
from guidance_nodes.sim.generate import generate
from guidance_nodes.sim.preview import make_preview


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, label: str, total: int, *, stream=sys.stderr) -> None:
        self.label, self.total, self.done, self.stream = label, total, 0, stream
        self.start = time.monotonic()

    def step(self) -> None:
        self.done += 1
        width = 30
        filled = int(width * self.done / max(1, self.total))
        elapsed = time.monotonic() - self.start
        self.stream.write(f'\r{self.label:<28} [{"#" * filled}{"." * (width - filled)}] '
                          f'{self.done}/{self.total} {elapsed:5.1f} s')
        if self.done >= self.total:
            self.stream.write('\n')
        self.stream.flush()


def generate_case(case: Case, out_dir: Path, *, rig_file: Path, preview: bool = True,
                  stream=sys.stderr) -> Path:
    """Write out_dir/<case>/ and return it."""
    rig = load_rig(rig_file)
    walk = build_world(case).walk
    # The bag's rig.yaml states how the rig was worn (its nominal height and pitch; the gait sways
    # about them).
    rig = with_mount(rig, Mount(height_m=walk.height_m, pitch_deg=walk.pitch_deg, roll_deg=0.0))
    depth_stamps, fish_stamps = case_stamps(case)
    progress = Progress(case.name, len(depth_stamps) + len(fish_stamps), stream=stream)
    keep: dict[str, object] = {}
    middle = fish_stamps[len(fish_stamps) // 2]

    def on_sample(sample) -> None:
        progress.step()
        if isinstance(sample, DepthSample) and sample.stamp_ns <= middle:
            keep['depth'] = sample
        if isinstance(sample, FisheyeSample) and sample.stamp_ns == middle:
            keep['fish'] = sample

    target = out_dir / case.name
    custom = {'guidance_sim.case': case.name, 'guidance_sim.seed': str(case.seed),
              'guidance_sim.purpose': case.purpose}
    file_rig = None
    # a rig to calibrate: rig.yaml is off what was rendered
    if case.extrinsics_offset is not None:
        file_rig = with_extrinsics(rig, *case.extrinsics_offset.apply(rig.R, rig.t))
        custom.update(rendered_extrinsics_data(rig))
    write_bag(target, generate(case, rig), rig, jpeg_quality=case.jpeg_quality,
              on_sample=on_sample,
              custom_data=custom, file_rig=file_rig)
    if preview and 'fish' in keep and 'depth' in keep:
        cv2.imwrite(str(target / 'preview.png'), make_preview(case.name, keep['fish'],
                                                              keep['depth'], rig),
                    [cv2.IMWRITE_PNG_COMPRESSION, 9])
    return target


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='guidance-sim',
                                     description=__doc__.strip().splitlines()[0])
    sub = parser.add_subparsers(dest='command', required=True)
    sub.add_parser('list', help='list the cases and what each is meant to test')
    gen = sub.add_parser('generate', help='generate one case or all of them')
    gen.add_argument('case', nargs='?', help='case name (see `guidance-sim list`)')
    gen.add_argument('--all', action='store_true', help='generate every case')
    gen.add_argument('--out', type=Path, required=True,
                     help='folder that receives one folder per case')
    gen.add_argument('--frames', type=int,
                     help="number of fisheye frames (default: the case's own)")
    gen.add_argument('--unpaired', action='store_true', help='depth at 30 Hz, fisheye at 15 Hz')
    gen.add_argument('--rig', type=Path, default=None, help='rig file (default: config/rig.yaml)')
    gen.add_argument('--no-preview', action='store_true', help='skip preview.png')
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == 'list':
        for case in CASES.values():
            mode = 'paired' if case.paired else 'unpaired'
            print(f'{case.name:<28} {case.frames:>2} frames, {mode}: {case.purpose}')
        return 0
    if args.all == bool(args.case):
        parser.error('give a CASE or --all (not both)')
    if args.frames is not None and not 1 <= args.frames <= 1000:
        parser.error('--frames must be between 1 and 1000')
    try:
        cases = list(CASES.values()) if args.all else [get_case(args.case)]
    except KeyError as err:
        parser.error(str(err.args[0]))
    rig_file = args.rig or paths.default_rig_file()
    try:
        for case in cases:
            if args.frames is not None:
                case = replace(case, frames=args.frames)
            if args.unpaired:
                case = replace(case, paired=False)
            target = generate_case(case, args.out, rig_file=rig_file, preview=not args.no_preview)
            print(target)
    except GuidanceError as err:
        print(f'guidance-sim: {err}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
