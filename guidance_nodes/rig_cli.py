# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-rig: rig files from other calibration tools.

    guidance-rig import camchain.yaml|calibration.json --out rig.yaml [--base RIG]
                 [--fisheye-camera N] [--depth-camera N] [--fov-deg DEG] [--force]

Reads a Kalibr camchain.yaml or a Basalt calibration.json (guidance_nodes.rig_import), writes a rig
file that loads as every rig.yaml does, and says what it took from where. Exit status: 0 written,
1 the calibration cannot be represented or read (the reason is printed), 2 usage.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

from guidance_nodes import paths
from guidance_nodes.errors import GuidanceError
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import save_rig
from guidance_nodes.rig_import import read_calibration
from guidance_nodes.rig_import import rig_from_calibration


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='guidance-rig',
                                     description=__doc__.strip().splitlines()[0])
    commands = parser.add_subparsers(dest='command', required=True)
    imp = commands.add_parser('import',
                              help='write a rig file from a Kalibr or Basalt calibration')
    imp.add_argument('calibration', type=Path,
                     help='Kalibr camchain.yaml or Basalt calibration.json')
    imp.add_argument('--out', type=Path, required=True, help='the rig file to write')
    imp.add_argument('--base', type=Path,
                     help='rig whose other values are kept (default: config/rig.yaml)')
    imp.add_argument(
        '--fisheye-camera', type=int, metavar='N',
        help='index of the fisheye in the file (default: 1, or 0 when it has one camera)')
    imp.add_argument('--depth-camera', type=int, metavar='N',
                     help='index of the depth camera (default: 0; none in a one-camera file)')
    imp.add_argument('--fov-deg', type=float,
                     help="the fisheye's field of view (default: the largest image "
                          'circle inside the picture)')
    imp.add_argument('--force', action='store_true', help='overwrite --out if it exists')
    return parser


def run_import(args: argparse.Namespace) -> int:
    if args.out.exists() and not args.force:
        print(f'guidance-rig: {args.out} exists; give --force to overwrite it', file=sys.stderr)
        return 1
    base_file = args.base or paths.default_rig_file()
    cameras = read_calibration(args.calibration)
    rig, notes = rig_from_calibration(cameras, base=load_rig(base_file),
                                      fisheye_index=args.fisheye_camera,
                                      depth_index=args.depth_camera, fov_deg=args.fov_deg,
                                      source=str(args.calibration))
    save_rig(rig, args.out)
    load_rig(args.out)   # what was written loads as any rig file does
    f = rig.fisheye
    print(
        f'guidance-rig: wrote {args.out}: fisheye {f.model} {f.width}x{f.height}, fov {f.fov_deg}'
        f' deg; depth {rig.depth.width}x{rig.depth.height}; other values from {base_file}')
    for note in notes:
        print(f'  {note}')
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return run_import(args)
    except GuidanceError as err:
        print(f'guidance-rig: {err}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
