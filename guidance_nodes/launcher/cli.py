"""guidance-launch: command line entry point."""
from __future__ import annotations

import argparse
import sys


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='guidance-launch', description='Start the guidance graph.')
    sub = parser.add_subparsers(dest='command', required=True)
    live = sub.add_parser('live', help='drivers and processing nodes, supervised')
    live.add_argument('--rig', help='rig.yaml (default: config/rig.yaml)')
    replay = sub.add_parser('replay', help='processing nodes fed from a bag')
    replay.add_argument('bag')
    replay.add_argument('--rate', type=float, default=1.0)
    replay.add_argument('--lockstep', action='store_true')
    replay.add_argument('--record')
    replay.add_argument('--rig')
    sub.add_parser('demo', help='replay the bundled bags and write pictures and a report')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    print(f'guidance-launch {args.command}: not implemented yet', file=sys.stderr)
    return 1


if __name__ == '__main__':
    sys.exit(main())
