# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Table III per case (the demo report's, for a closing note) from a recorded replay of the bags.

Usage: .venv/bin/python benchmarks/door_table.py REC_DIR [--bags DIR] [CASE ...]

REC_DIR is a folder of recorded output bags, one per case (benchmarks/record_bags.py). For each
case with doors in view it prints the Markdown Table III of guidance_nodes/launcher/report.py:
the detector run offline on the case's captures with the floor that replay made (CPU ms per
capture, Hd and Dd per hypothesis kind) and the whole graph's found / in view, false doors and
confirmation delays from the recording; then the pooled figures and the Door commands spoken.
"""
from __future__ import annotations

import argparse
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from guidance_nodes import paths  # noqa: E402
from guidance_nodes.launcher.report import table_iii_lines  # noqa: E402
from guidance_nodes.scoring.case import evaluate_case  # noqa: E402
from guidance_nodes.scoring.door_table import HYPOTHESIS_KINDS, recorded_door_table  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('recordings', type=Path)
    parser.add_argument('cases', nargs='*')
    parser.add_argument('--bags', type=Path, default=None,
                        help='the input bags (default: the bundled bags/)')
    args = parser.parse_args(argv)
    bags = sorted(p.parent for p in (args.bags or paths.bags_dir()).glob('*/metadata.yaml')
                  if (args.recordings / p.parent.name).is_dir()
                  and (not args.cases or p.parent.name in args.cases))
    pooled = {'found': 0, 'in view': 0, 'false': 0, 'doors': 0, 'published doors': 0,
              'announcements': 0}
    kinds = {k: [0, 0, 0] for k in HYPOTHESIS_KINDS}
    for bag in bags:
        ev = evaluate_case(bag, args.recordings / bag.name)
        if ev.doors is None or not ev.doors.in_view:
            continue
        table = recorded_door_table(bag, args.recordings / bag.name)
        print('\n'.join(table_iii_lines(ev, table)))
        said = [c for c in ev.commands if c.startswith('Door')]
        print(
            f'Door commands: {len(said)}'
            f' {said}{" (repeated)" if len(set(said)) < len(said) else ""}\n')
        pooled['found'] += ev.doors.verified
        pooled['in view'] += ev.doors.in_view
        pooled['false'] += ev.false_doors
        pooled['doors'] += len(ev.door_delays)
        pooled['published doors'] += sum(d.first_found is not None for d in ev.door_delays)
        pooled['announcements'] += len(said)
        for k in HYPOTHESIS_KINDS:
            s = table.kinds[k]
            kinds[k] = [kinds[k][0] + s.in_view, kinds[k][1] + s.in_hypotheses, kinds[k][2]
                        + s.verified]
    print(f'pooled: {pooled}; per kind (in view, in hypotheses, verified): {kinds}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
