# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The paper's Table IV per case from recorded replays, with the issue's checks.

The replays are those benchmarks/record_bags.py records.

    .venv/bin/python benchmarks/floor_table.py REC_DIR [CASE ...]

Per floor case (named indoor*/outdoor*, as test_regression decides): P, R, A1, A2, AR, the true
visible floor area (the truth mask on the true plane) and A2's share of it; then the means, the
worst case, and the spoken sector bins over every case, each sector on its own.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path
import sys

from guidance_nodes import paths
from guidance_nodes.scoring.case import evaluate_case
from guidance_nodes.sectors import SECTOR_NAMES
import numpy as np


def is_floor_case(name: str) -> bool:
    return name.startswith(('indoor', 'outdoor'))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('recordings', type=Path)
    parser.add_argument('cases', nargs='*')
    args = parser.parse_args(argv)
    names = sorted(p.name for p in args.recordings.iterdir()
                   if (p / 'metadata.yaml').is_file() and (not args.cases or p.name in args.cases))
    print(
        f'{"case":30s} {"P":>6s} {"R":>6s} {"A1":>6s} {"A2":>7s} {"AR":>6s} {"A2true":>7s}'
        f' {"A2/At":>6s} {"sectors":>8s}')
    floor, matches, total, per_sector = [], 0, 0, {n: [] for n in SECTOR_NAMES}
    for name in names:
        ev = evaluate_case(paths.bags_dir() / name, args.recordings / name)
        if ev.sector_score is not None:
            matches, total = matches + ev.sector_matches, total + ev.sector_total
            frames = ev.sector_total // len(SECTOR_NAMES)
            for sector, share in ev.sector_score.per_sector.items():
                per_sector[sector].append((share * ev.sector_score.total / len(SECTOR_NAMES),
                                           frames))
        if not is_floor_case(name) or ev.floor is None:
            print(f'{name:30s} {"":>48s} {ev.sector_share:8.2f}')
            continue
        f = ev.floor
        floor.append((name, f.precision, f.recall, ev.a2_share))
        print(
            f'{name:30s} {f.precision:6.3f} {f.recall:6.3f} {ev.a1_m2:6.2f} {ev.a2_m2:7.2f}'
            f' {ev.area_ratio:6.2f} {ev.a2_truth_m2:7.2f} {ev.a2_share:6.2f}'
            f' {ev.sector_share:8.2f}')
    if floor:
        p = np.array([x[1] for x in floor])
        r = np.array([x[2] for x in floor])
        share = np.array([x[3] for x in floor])
        print(
            f'floor cases {len(floor)}: mean P {np.nanmean(p):.3f} R {np.nanmean(r):.3f}; lowest P'
            f' {np.nanmin(p):.3f} ({floor[int(np.nanargmin(p))][0]}), lowest R {np.nanmin(r):.3f}'
            f' ({floor[int(np.nanargmin(r))][0]}), lowest A2/A2true {np.nanmin(share):.2f}'
            f' ({floor[int(np.nanargmin(share))][0]})')
    if total:
        sectors = ', '.join(f'{n} {sum(m for m, _ in v) / max(sum(k for _, k in v), 1):.3f}'
                            for n, v in per_sector.items())
        print(f'spoken sector bins {matches}/{total} = {matches / total:.3f} ({sectors})')
    return 0 if not math.isnan(total) else 1


if __name__ == '__main__':
    sys.exit(main())
