# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
guidance-launch: command line entry point (live, replay, demo, reindex).

Every node runs in its own process with its parameters from config/<node>.yaml; `--param
NODE.NAME:=VALUE` (repeatable) overrides one. Ctrl-C or SIGTERM stops every node within 5 s.
Exit status: 0 done, 1 an error (a bag, a rig, a record folder, a node that cannot start), 2 usage,
130 a replay or demo interrupted by Ctrl-C / SIGTERM (live ends that way normally: 0).
"""
from __future__ import annotations

import argparse
from pathlib import Path
import signal
import sys
import threading

from guidance_nodes import paths
from guidance_nodes.errors import GuidanceError
from guidance_nodes.launcher.graph import ALL_NODES
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.graph import select_nodes


def _positive(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f'{text} is not a positive number')
    return value


def _count(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f'{text} is not a positive whole number')
    return value


def _add_common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--param', action='append', default=[], metavar='NODE.NAME:=VALUE',
                        help='override one node parameter (repeatable), e.g. guidance.repeat_s:=3')
    parser.add_argument('--verbose', action='store_true',
                        help="show the nodes' output on the terminal")
    parser.add_argument('--skip', action='append', default=[], metavar='NODE',
                        help='leave one node out of the graph (repeatable; for debugging)')


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='guidance-launch',
                                     description='Start the guidance graph.')
    sub = parser.add_subparsers(dest='command', required=True)
    live = sub.add_parser('live', help='drivers and processing nodes, supervised')
    live.add_argument('--rig', type=Path, help='rig.yaml (default: config/rig.yaml)')
    live.add_argument('--record', type=Path, metavar='OUT_BAG',
                      help='record the sensor inputs to a new bag')
    _add_common(live)
    replay = sub.add_parser('replay', help='processing nodes fed from a bag')
    replay.add_argument('bag', type=Path)
    timing = replay.add_mutually_exclusive_group()
    timing.add_argument('--rate', type=_positive, default=1.0,
                        help='recorded timing times R (default 1)')
    timing.add_argument('--lockstep', action='store_true',
                        help='next capture only after /guidance/sectors answered the previous one')
    replay.add_argument('--record', type=Path, metavar='OUT_BAG',
                        help='record every output to a new bag')
    replay.add_argument('--rig', type=Path, help="rig.yaml (default: the bag's own)")
    replay.add_argument(
        '--timeout', type=_positive, default=5.0, metavar='S',
        help='a capture not answered within S seconds counts as dropped (default 5)')
    replay.add_argument('--max-frames', type=_count, metavar='N', help='replay at most N captures')
    _add_common(replay)
    demo = sub.add_parser('demo', help='replay the bundled bags and write pictures and a report')
    demo.add_argument('--out', type=Path,
                      help='parent of the new output folder (default ./demo_out)')
    demo.add_argument(
        '--max-frames', type=_count, metavar='N',
        help='at most N captures per bag (default 10: the demo then takes a minute or two)')
    demo.add_argument('--bags', type=Path, help='folder of bags (default: the bundled bags/)')
    _add_common(demo)
    reindex = sub.add_parser(
        'reindex', help='rebuild the metadata.yaml of a recording cut off before it was finished'
    )
    reindex.add_argument('bag', type=Path)
    return parser


def _say(text: str) -> None:
    print(f'[guidance-launch] {text}', file=sys.stderr, flush=True)


def _install_stop_handlers() -> threading.Event:
    """
    SIGINT and SIGTERM set the returned event.

    A second Ctrl-C is handled the same way (no traceback).
    """
    stop = threading.Event()

    def handler(signum, _frame):
        if not stop.is_set():
            _say(f'{signal.Signals(signum).name}: stopping the nodes')
        stop.set()
    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    return stop


def _live(args, stop: threading.Event) -> int:
    from guidance_nodes.launcher.live import run_live
    counts = run_live(rig_file=args.rig or paths.default_rig_file(), record=args.record,
                      overrides=tuple(args.param), stop=stop,
                      nodes=select_nodes(ALL_NODES, args.skip),
                      echo_nodes=True, say=_say)
    if counts is not None:
        _say(f'recorded {sum(counts.values())} messages to {args.record}')
    return 0


def _replay(args, stop: threading.Event) -> int:
    from guidance_nodes.launcher.progress import summary_text
    from guidance_nodes.launcher.replay import ReplayJob
    from guidance_nodes.launcher.replay import ReplayOptions
    from guidance_nodes.launcher.replay import run_replay
    options = ReplayOptions(rate=args.rate, lockstep=args.lockstep, rig=args.rig,
                            overrides=tuple(args.param),
                            answer_timeout_s=args.timeout, max_captures=args.max_frames,
                            nodes=select_nodes(PROCESSING_NODES, args.skip),
                            echo_nodes=args.verbose, progress=True, say=_say)
    results = run_replay([ReplayJob(args.bag, args.record)], options, stop=stop)
    for stats in results:
        print(summary_text(stats), file=sys.stderr, flush=True)
    if args.record is not None:
        _say(f'outputs recorded to {args.record}')
    return 130 if stop.is_set() else 0


def _demo(args, stop: threading.Event) -> int:
    from guidance_nodes.launcher.demo import run_demo
    out = run_demo(out_parent=args.out, max_frames=args.max_frames, bags=args.bags,
                   overrides=tuple(args.param), nodes=select_nodes(PROCESSING_NODES, args.skip),
                   echo_nodes=args.verbose, stop=stop, say=_say)
    print(out)
    return 130 if stop.is_set() else 0


def _reindex(args, _stop: threading.Event) -> int:
    from guidance_nodes.launcher.reindex import reindex
    print(reindex(args.bag).summary(), file=sys.stderr, flush=True)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    stop = _install_stop_handlers()
    try:
        return {'live': _live, 'replay': _replay, 'demo': _demo,
                'reindex': _reindex}[args.command](args, stop)
    except GuidanceError as err:
        print(f'guidance-launch {args.command}: error: {err}', file=sys.stderr, flush=True)
        return 1


if __name__ == '__main__':
    sys.exit(main())
