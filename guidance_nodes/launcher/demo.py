# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`guidance-launch demo`.

Replay the bundled bags and leave pictures and a report a person can read.

Into a NEW folder (demo_out/<timestamp>/ under the current directory, or under --out; never
overwriting): recordings/<case>/ (every output, rosbag2), pictures/<case>_overlay_<i>.png and
<case>_grid.png, contact_sheet.png, commands.txt, speech/*.wav (when espeak-ng is installed),
logs/ (each node's output) and report.md. The graph starts once and replays the bags one after
the other in lockstep; --max-frames N (default DEFAULT_MAX_FRAMES) bounds the captures per bag
so the demo stays within about two minutes on a small machine.
"""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
import shutil
import threading
import time

import cv2
from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import read_topics
from guidance_nodes.errors import GuidanceError
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.pictures import contact_sheet
from guidance_nodes.launcher.pictures import grid_picture
from guidance_nodes.launcher.pictures import labelled
from guidance_nodes.launcher.pictures import pick_evenly
from guidance_nodes.launcher.progress import ReplayStats
from guidance_nodes.launcher.progress import summary_text
from guidance_nodes.launcher.replay import ReplayJob
from guidance_nodes.launcher.replay import ReplayOptions
from guidance_nodes.launcher.replay import run_replay
from guidance_nodes.launcher.report import CaseReport
from guidance_nodes.launcher.report import write_report
from guidance_nodes.scoring.case import evaluate_case
from guidance_nodes.scoring.case import EVALUATED_TOPICS
from guidance_nodes.scoring.door_table import recorded_door_table
from msg_adapters import image_to_array
from msg_adapters import occupancy_to_grid
import numpy as np

DEFAULT_MAX_FRAMES = 10
OVERLAYS_PER_CASE = 4


def bundled_bags(folder: Path | None = None) -> list[Path]:
    """Every rosbag2 folder directly under bags/ (or `folder`), sorted by name."""
    folder = Path(folder) if folder else paths.bags_dir()
    bags = sorted(p for p in folder.glob('*')
                  if (p / 'metadata.yaml').is_file()) if folder.is_dir() else []
    if not bags:
        raise GuidanceError(
            f'no bags in {folder} (make them with: guidance-sim generate --all --out {folder})'
        )
    return bags


def new_output_folder(parent: Path | None) -> Path:
    """parent/<YYYYmmdd-HHMMSS>[-n], created now, so nothing existing is ever written into."""
    parent = Path(parent) if parent else Path.cwd() / 'demo_out'
    stamp = time.strftime('%Y%m%d-%H%M%S')
    for n in range(1000):
        out = parent / (stamp if n == 0 else f'{stamp}-{n}')
        try:
            out.mkdir(parents=True)
            return out
        except FileExistsError:
            continue
    raise GuidanceError(f'cannot find a new folder name under {parent}')


def run_demo(*, out_parent: Path | None = None, max_frames: int | None = None, bags: Path
             | None = None,
             overrides: tuple[str, ...] = (), nodes: tuple[NodeSpec, ...] = PROCESSING_NODES,
             echo_nodes: bool = False, stop: threading.Event | None = None, env: dict[str, str]
             | None = None,
             say: Callable[[str], None] = print) -> Path:
    """Replay, evaluate and write the report; returns the output folder."""
    started = time.monotonic()
    inputs = bundled_bags(bags)
    out = new_output_folder(out_parent)
    say(f'demo: {len(inputs)} bags -> {out}')
    speech_dir = out / 'speech'
    speech: tuple[str, ...]
    if shutil.which('espeak-ng'):
        speech_dir.mkdir()
        speech = (f'speech.wav_dir:={speech_dir}',)
    else:
        speech = ('speech.enabled:=false',)
    jobs = [ReplayJob(bag, out / 'recordings' / bag.name) for bag in inputs]
    speech = speech if any(spec.name == 'speech' for spec in nodes) else ()
    options = ReplayOptions(lockstep=True, overrides=speech + tuple(overrides), nodes=nodes,
                            env=env,
                            max_captures=max_frames or DEFAULT_MAX_FRAMES,
                            log_dir=out / 'logs', echo_nodes=echo_nodes, say=say)
    (out / 'recordings').mkdir()
    # an interrupted run: fewer
    results = {stats.bag: stats for stats in run_replay(jobs, options, stop=stop)}
    replayed_s = time.monotonic() - started
    for stats in results.values():
        say(summary_text(stats))
    cases = [_case_report(job, results[job.bag.name],
                          out) for job in jobs if job.bag.name in results]
    _attribute_wavs(cases, speech_dir, out)
    _write_commands(out / 'commands.txt', cases)
    _write_png(out / 'contact_sheet.png', contact_sheet([(c.evaluation.case,
                                                          c.thumbnails) for c in cases]))
    elapsed = time.monotonic() - started
    notes = [
        (
            f'{len(cases)} bundled bags replayed in lockstep through the whole graph (one process'
            f' per node), at most {options.max_captures} captures per bag: {elapsed:.0f} s in all,'
            f' of which {replayed_s:.0f} s starting the graph and replaying,'
            f' {elapsed - replayed_s:.0f} s scoring and drawing.'),
        (
            '' if shutil.which('espeak-ng')
            else 'espeak-ng is not installed: the commands are text only.'),
    ]
    write_report(out / 'report.md', cases, title='Guidance graph demo', notes=notes)
    say(f'demo done in {elapsed:.0f} s')
    return out


def _case_report(job: ReplayJob, stats: ReplayStats, out: Path) -> CaseReport:
    recorded = read_topics(job.record, (*EVALUATED_TOPICS, topics.GUIDANCE_OVERLAY))
    evaluation = evaluate_case(job.bag, job.record, recorded=recorded)
    report = CaseReport(evaluation=evaluation, stats=stats)
    if evaluation.doors is not None and evaluation.doors.in_view:
        report.door_table = recorded_door_table(job.bag, job.record)
    pictures = out / 'pictures'
    pictures.mkdir(exist_ok=True)
    for i, message in enumerate(pick_evenly(recorded[topics.GUIDANCE_OVERLAY], OVERLAYS_PER_CASE)):
        picture = labelled(image_to_array(message.msg),
                           f'{evaluation.case}  t={message.stamp_ns / 1e9:.2f} s')
        rel = Path('pictures') / f'{evaluation.case}_overlay_{i}.png'
        _write_png(out / rel, picture)
        report.overlays.append(rel)
        report.thumbnails.append(cv2.resize(picture, (320, 240), interpolation=cv2.INTER_AREA))
    grids = [(m.stamp_ns, occupancy_to_grid(m.msg)) for m in recorded[topics.FREE_SPACE_GRID]]
    if grids:   # the capture that saw the most free floor shows the most
        stamp, (cells, resolution_m,
                origin_xy) = max(grids, key=lambda g: int(np.count_nonzero(g[1][0] == 0)))
        sectors = {m.stamp_ns: list(m.msg.ranges) for m in recorded[topics.GUIDANCE_SECTORS]}
        picture = grid_picture(cells, resolution_m, origin_xy, sectors_m=sectors.get(stamp))
        rel = Path('pictures') / f'{evaluation.case}_grid.png'
        _write_png(out / rel, labelled(picture,
                                       f'{evaluation.case}: free space at t={stamp / 1e9:.2f} s'))
        report.grid = rel
    return report


def _write_png(path: Path, bgr: np.ndarray) -> None:
    # fast; the pictures are for looking at
    cv2.imwrite(str(path), bgr, [cv2.IMWRITE_PNG_COMPRESSION, 1])


def _attribute_wavs(cases: list[CaseReport], speech_dir: Path, out: Path) -> None:
    """Each WAV goes to the case whose replay was running when the file was written."""
    if not speech_dir.is_dir():
        return
    for wav in sorted(speech_dir.glob('*.wav'), key=lambda p: p.stat().st_mtime):
        written = wav.stat().st_mtime
        for case in cases:
            if case.stats.started_unix_s <= written <= case.stats.ended_unix_s + 2.0:
                case.wavs.append(wav.relative_to(out))
                break


def _write_commands(path: Path, cases: list[CaseReport]) -> None:
    lines = []
    for c in cases:
        lines.append(f'{c.evaluation.case}:')
        lines += [f'  {text}' for text in c.evaluation.commands] or ['  (nothing spoken)']
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')


__all__ = ['run_demo', 'bundled_bags', 'new_output_folder', 'DEFAULT_MAX_FRAMES']
