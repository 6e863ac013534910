# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The demo's short Markdown report: per-case scores, timing, pictures and the spoken commands."""
from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field
import math
from pathlib import Path

from guidance_nodes.launcher.progress import ReplayStats
from guidance_nodes.scoring.case import CaseEvaluation
from guidance_nodes.scoring.door_table import DoorTable
from guidance_nodes.scoring.door_table import HYPOTHESIS_KINDS


@dataclass
class CaseReport:
    evaluation: CaseEvaluation
    stats: ReplayStats
    overlays: list[Path] = field(default_factory=list)   # relative to the report
    grid: Path | None = None
    wavs: list[Path] = field(default_factory=list)
    # small BGR copies of the overlays, for the sheet
    thumbnails: list = field(default_factory=list)
    # the detector offline on the case (Table III)
    door_table: DoorTable | None = None


def _fmt(value: float | None, digits: int = 3) -> str:
    return 'n/a' if value is None or (isinstance(value, float)
                                      and math.isnan(value)) else f'{value:.{digits}f}'


def _doors(ev: CaseEvaluation) -> str:
    if ev.doors is not None:
        found = (
            f'{ev.doors.in_hypotheses} of {ev.doors.in_view} in view found' if ev.doors.in_view
            else 'none in view')
        return f'{found}, {ev.false_doors} false'
    return f'{ev.doors_detected} detections, score n/a'


def _share(part: int, whole: int) -> str:
    return f'{100 * part / whole:.1f} % ({part}/{whole})' if whole else 'n/a'


def _delays(ev: CaseEvaluation) -> str:
    """Per true door: captures from its first in view to its first published ('never')."""
    if not ev.door_delays:
        return 'n/a'
    words = [
        'never' if d.captures is None else f'{d.captures} ({d.seconds:.2f} s)'
        for d in ev.door_delays]
    return ', '.join(words)


def table_iii_lines(ev: CaseEvaluation, table: DoorTable | None) -> list[str]:
    """
    Return the lines of the case's Table III in Markdown.

    The detector offline per hypothesis kind (its CPU time per capture, Hd, Dd, on the floor this
    replay made), then the whole graph (found / in view and false doors per capture as published,
    and the confirmation delay of each true door).
    """
    if ev.doors is None or not ev.doors.in_view:
        return []
    lines = ['| hypotheses | time (ms per capture) | Hd | Dd | found / in view | false '
             '| confirmation delay (captures from first in view to first published, per door) |',
             '| --- | ---: | ---: | ---: | ---: | ---: | --- |']
    for i, kind in enumerate(HYPOTHESIS_KINDS if table is not None else ()):
        score = table.kinds[kind]
        time_ms = _fmt(table.detect_ms, 1) if i == 0 else '(the same pass)'
        lines.append(f'| {kind} | {time_ms} | {_share(score.in_hypotheses, score.in_view)} | '
                     f'{_share(score.verified, score.in_hypotheses)} | | | |')
    lines.append(
        f'| whole graph (tracked, published) | | | | {_share(ev.doors.verified, ev.doors.in_view)}'
        f' | {ev.false_doors} | {_delays(ev)} |')
    return [
        (
            f'Table III: doors of {ev.case} ({ev.doors.frames} captures; time, Hd, Dd: the'
            ' detector offline on the captures with the floor this replay made; the rest:'
            ' /doors/poses as recorded):'),
        '',
        *lines,
        '',
    ]


def write_report(path: Path, cases: list[CaseReport], *, title: str, notes: list[str]) -> None:
    lines = [
        f'# {title}',
        '',
        *notes,
        '',
        (
            '| case | captures | answered | dropped | P | R | A1 m2 | A2 m2 | AR | A2 / true |'
            ' sectors | grid IoU | doors | captures/s | latency median ms |'),
        (
            '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |'
            ' --- | ---: | ---: |'),
    ]
    for c in cases:
        ev, st = c.evaluation, c.stats
        p = getattr(ev.floor, 'precision', None)
        r = getattr(ev.floor, 'recall', None)
        lines.append(
            f'| {ev.case} | {st.captures_in} | {st.answered} | {st.dropped} | {_fmt(p)} |'
            f' {_fmt(r)} | {_fmt(ev.a1_m2, 2)} | {_fmt(ev.a2_m2, 1)} | {_fmt(ev.area_ratio, 2)} |'
            f' {_fmt(ev.a2_share, 2)} | {_fmt(ev.sector_share, 2)} | {_fmt(ev.grid_iou, 2)} |'
            f' {_doors(ev)} | {st.captures_per_s:.1f} | {_fmt(st.latency_ms("median"), 0)} |')
    lines += [
        '',
        (
            'P, R: floor precision and recall over fisheye pixels against the simulated truth; A1,'
            " A2: floor area from depth alone and after expansion (the paper's Table IV), AR = A2"
            ' / A1; A2 / true: A2 over the true visible floor area (the truth mask on the true'
            " plane); sectors: share of sectors whose spoken distance bin equals the truth's;"
            " grid IoU: free cells of /free_space/grid against the simulator's walkable cells in"
            " the fisheye's view (from the scene's geometry); latency: capture published to its"
            ' /guidance/sectors.'),
        '',
        '![contact sheet](contact_sheet.png)',
        '',
    ]
    for c in cases:
        ev = c.evaluation
        lines += [f'## {ev.case}', '']
        for what, why in ev.notes.items():
            lines.append(f'- {what}: n/a or partial - {why}')
        if ev.notes:
            lines.append('')
        lines += table_iii_lines(ev, c.door_table)
        lines += [f'![{ev.case} overlay]({p.as_posix()})' for p in c.overlays]
        if c.grid is not None:
            lines += [
                '',
                (
                    'Free-space grid of the capture with the most free floor (white free, black'
                    " occupied, grey unknown, green the sectors' free distances, red the user):"
                ),
                '',
                f'![{ev.case} free space]({c.grid.as_posix()})',
            ]
        spoken = ', '.join(f'"{t}"' for t in ev.commands) or '(nothing spoken)'
        lines += ['', f'Spoken: {spoken}', '']
        if c.wavs:
            lines += ['Sound: ' + ', '.join(f'[{w.name}]({w.as_posix()})' for w in c.wavs), '']
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
