"""The regression suite: every bundled bag through the whole multi-process graph, in lockstep, scored.

The graph starts once (one process per node, as `guidance-launch replay` starts it) and replays
bags/*/ one after the other with every output recorded; guidance_nodes.scoring.case scores each
recording. Asserted, failing below (nothing is expected to fail, and a missing bag, node, truth or
score is a failure; only the contract checker, which lives in the shared folder outside this
repository, is skipped where that folder is absent):
- per case, at the level measured (MEASURED) less a stated noise margin: floor P and R, the
  share of spoken sector bins equal to the truth, the grid's IoU with the simulator's walkable
  cells, and doors: no false door and the doors found (of those in view) together;
- pooled, what README.md claims and the open issues' targets, whichever is higher (less the
  margin for the README's figure): floor mean P, mean R and lowest case P over the floor cases,
  the sector share over the README's 12 cases (not the calibration input), the doors found over
  all cases.
When the README's figures or a target are raised, raise them here in the same commit.

Margins: the critical path (floor, free space, sectors) is deterministic in lockstep (recordings
of different runs compare equal), so its margins only absorb float noise: 0.005 on P and R,
1 % on the sector share, 0.01 on the grid IoU. door_detection is a side branch that skips a
capture when it falls behind under load: 1 door per case and 3 over all cases.
"""
from __future__ import annotations

import importlib.util
import math
import statistics
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from guidance_nodes import paths
from guidance_nodes.bag_reading import read_topics
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.replay import ReplayJob, ReplayOptions, run_replay
from guidance_nodes.scoring.case import CaseEvaluation, evaluate_case
from guidance_nodes.sim.bag_writer import rendered_extrinsics
from msg_adapters import stamp_to_ns

BAGS = sorted(p.parent for p in paths.bags_dir().glob('*/metadata.yaml'))
CHECK_CONTRACT = paths.check_contract_tool()
SECTORS_PER_CASE = 50   # 10 captures x 5 sectors


@dataclass(frozen=True)
class Measured:
    """A case's figures, measured on main 28efe40 (2026-12-21; lockstep, every capture answered)."""

    precision: float
    recall: float
    sector_matches: int       # of SECTORS_PER_CASE
    grid_iou: float           # against the simulator's walkable cells (scoring.sectors.WalkableTruth)
    doors_found: int          # true doors in view matched by a detection, over the case's frames
    doors_in_view: int


MEASURED = {
    'calibration_room': Measured(0.7615, 0.9489, 43, 0.710, 0, 0),     # rig.yaml off on purpose (below)
    'clutter_office_unpaired': Measured(0.9747, 0.9187, 49, 0.598, 0, 0),
    'door1_corridor_natural': Measured(0.9797, 0.9643, 45, 0.813, 0, 30),
    'door2_office_natural': Measured(0.9642, 0.9560, 42, 0.627, 8, 20),
    'door3_hall_artificial': Measured(0.9869, 0.9393, 47, 0.641, 2, 39),
    'door4_dim_artificial': Measured(0.9836, 0.9376, 42, 0.825, 4, 39),
    'door5_bright_artificial': Measured(0.9960, 0.9340, 44, 0.656, 0, 30),
    'indoor1_natural': Measured(0.9908, 0.9761, 46, 0.817, 3, 9),
    'indoor2_natural_bright': Measured(0.9938, 0.9519, 48, 0.876, 0, 0),
    'indoor3_artificial': Measured(0.9978, 0.9608, 45, 0.587, 2, 19),
    'indoor4_dim': Measured(0.9819, 0.9789, 47, 0.837, 0, 8),
    'outdoor1_similar_colours': Measured(0.9798, 0.9102, 44, 0.563, 0, 0),
    'outdoor2_irregular': Measured(0.9970, 0.9705, 50, 0.891, 0, 0),
}
# README.md "Where it stands" and the open issues' targets (issue 4: floor, issue 5: sectors).
README_FLOOR_MEAN_P, README_FLOOR_MEAN_R, README_FLOOR_LOWEST_P = 0.990, 0.958, 0.980
README_SECTOR_SHARE = 0.915
TARGET_FLOOR_MEAN_P, TARGET_FLOOR_MEAN_R, TARGET_FLOOR_LOWEST_P = 0.99, 0.95, 0.97
TARGET_SECTOR_SHARE = 0.90
P_R_MARGIN, SECTOR_MARGIN, IOU_MARGIN = 0.005, 0.01, 0.01
DOOR_MARGIN_PER_CASE, DOOR_MARGIN_POOLED = 1, 3


def is_calibration_input(bag: Path) -> bool:
    """A bag for guidance-calibrate: its rig.yaml is off the extrinsics it was rendered with, on purpose.

    Replayed and asserted per case like every bag (it guards the graph on an uncalibrated rig), but
    not one of the README's cases, so outside the pooled figures.
    """
    return rendered_extrinsics(bag) is not None


def is_floor_case(bag: Path) -> bool:
    """A floor case of the paper's Table IV (README's floor figures): indoor* and outdoor*."""
    return bag.name.startswith(('indoor', 'outdoor'))


def least(readme: float, target: float, margin: float) -> float:
    """What a pooled figure must reach: the README's figure less the margin, never below the target."""
    return max(readme - margin, target)


def door_floor(found_today: int, margin: int) -> int:
    """Doors that must still be found: today's less the margin, but one at least where some are found."""
    return max(found_today - margin, 1) if found_today else 0


@pytest.fixture(scope='module')
def replayed(tmp_path_factory) -> dict[str, tuple[Path, Path, object, CaseEvaluation]]:
    """{bag name: (input bag, recorded bag, ReplayStats, CaseEvaluation)} for every bundled bag."""
    assert BAGS, f'no bundled bags in {paths.bags_dir()}'
    assert sorted(b.name for b in BAGS) == sorted(MEASURED), 'a bag without measured figures (or figures without a bag)'
    missing = [spec.module for spec in PROCESSING_NODES if importlib.util.find_spec(spec.module) is None]
    assert not missing, f'node modules missing: {missing}'
    out = tmp_path_factory.mktemp('regression')
    jobs = [ReplayJob(bag, out / bag.name) for bag in BAGS]
    options = ReplayOptions(lockstep=True, nodes=PROCESSING_NODES, overrides=('speech.enabled:=false',),
                            log_dir=out / 'logs', progress=False, answer_timeout_s=10.0,
                            say=lambda text: print(text, file=sys.stderr))
    results = run_replay(jobs, options)
    assert len(results) == len(jobs)
    return {job.bag.name: (job.bag, job.record, stats, evaluate_case(job.bag, job.record))
            for job, stats in zip(jobs, results)}


def _evaluation(replayed, bag: Path) -> CaseEvaluation:
    return replayed[bag.name][3]


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_every_capture_is_answered_and_the_recording_meets_the_contract(replayed, bag):
    in_bag, out_bag, stats, ev = replayed[bag.name]
    assert stats.captures_in > 0 and ev.captures > 0 and stats.dropped == 0, stats.dropped_stamps_ns
    if not CHECK_CONTRACT.is_file():   # outside this repository: a clone on its own has no checker
        pytest.skip(f'the contract checker {CHECK_CONTRACT} is absent: the shared folder is not beside this '
                    f'clone (set {paths.SHARED_DIR_ENV} to it); every capture was answered')
    result = subprocess.run([sys.executable, str(CHECK_CONTRACT), str(out_bag), '--inputs', str(in_bag)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_floor_precision_and_recall_of_each_case(replayed, bag):
    ev, today = _evaluation(replayed, bag), MEASURED[bag.name]
    assert ev.floor is not None, ev.notes
    assert not ev.notes.get('floor'), ev.notes          # every truth frame had its expanded mask
    assert ev.floor.precision >= today.precision - P_R_MARGIN, (ev.floor, today)
    assert ev.floor.recall >= today.recall - P_R_MARGIN, (ev.floor, today)


def test_floor_precision_and_recall_over_the_floor_cases(replayed):
    floor = {b.name: _evaluation(replayed, b).floor for b in BAGS if is_floor_case(b)}
    assert len(floor) == 6 and all(s is not None and not math.isnan(s.precision) for s in floor.values()), floor
    table = '\n'.join(f'{n}: P {s.precision:.4f} R {s.recall:.4f}' for n, s in floor.items())
    mean_p = statistics.mean(s.precision for s in floor.values())
    mean_r = statistics.mean(s.recall for s in floor.values())
    lowest_p = min(s.precision for s in floor.values())
    assert mean_p >= least(README_FLOOR_MEAN_P, TARGET_FLOOR_MEAN_P, P_R_MARGIN), f'mean P {mean_p:.4f}\n{table}'
    assert mean_r >= least(README_FLOOR_MEAN_R, TARGET_FLOOR_MEAN_R, P_R_MARGIN), f'mean R {mean_r:.4f}\n{table}'
    assert lowest_p >= least(README_FLOOR_LOWEST_P, TARGET_FLOOR_LOWEST_P, P_R_MARGIN), f'lowest P\n{table}'


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_spoken_sector_bins_and_grid_of_each_case(replayed, bag):
    ev, today = _evaluation(replayed, bag), MEASURED[bag.name]
    assert ev.sector_total == SECTORS_PER_CASE and not ev.missing_answers, (ev.sector_total, ev.missing_answers)
    assert ev.sector_share >= today.sector_matches / SECTORS_PER_CASE - SECTOR_MARGIN, \
        f'{ev.sector_matches} of {ev.sector_total} sector bins equal to the truth, {today.sector_matches} measured'
    assert ev.grid_iou >= today.grid_iou - IOU_MARGIN, (ev.grid_iou, today.grid_iou, ev.notes)
    assert len(ev.grid_ious) == ev.captures, ev.grid_ious   # one grid per capture, each scored


def test_spoken_sector_bins_over_all_cases(replayed):
    cases = [b for b in BAGS if not is_calibration_input(b)]
    assert len(cases) == 12                              # README: 549 of 600
    evaluations = [_evaluation(replayed, b) for b in cases]
    matches, total = sum(ev.sector_matches for ev in evaluations), sum(ev.sector_total for ev in evaluations)
    assert total == SECTORS_PER_CASE * len(cases)
    table = '\n'.join(f'{ev.case}: {ev.sector_matches}/{ev.sector_total}' for ev in evaluations)
    assert matches / total >= least(README_SECTOR_SHARE, TARGET_SECTOR_SHARE, SECTOR_MARGIN), \
        f'{matches}/{total} sector bins equal to the truth\n{table}'


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_no_false_door_and_the_doors_found_in_each_case(replayed, bag):
    """Asserted together: 'no false door' alone would pass a detector that finds nothing."""
    ev, today = _evaluation(replayed, bag), MEASURED[bag.name]
    assert ev.doors is not None, ev.notes
    assert ev.doors.in_view == today.doors_in_view, ev.doors     # the bag's truth, read as before
    assert ev.false_doors == 0, ev.doors
    assert ev.doors.verified >= door_floor(today.doors_found, DOOR_MARGIN_PER_CASE), \
        f'{ev.doors.verified} of {ev.doors.in_view} doors in view found, {today.doors_found} measured'


def test_doors_found_over_all_cases(replayed):
    doors = [_evaluation(replayed, b).doors for b in BAGS]
    found = sum(d.verified for d in doors)
    assert sum(d.false_doors for d in doors) == 0
    assert found >= door_floor(sum(m.doors_found for m in MEASURED.values()), DOOR_MARGIN_POOLED), \
        {b.name: (d.verified, d.in_view) for b, d in zip(BAGS, doors)}


def test_every_recording_carries_the_tf_tree(replayed):
    """/tf_static once per recording (latched: also in the bags replayed after the first), /tf per plane."""
    for name, (_in_bag, out_bag, _stats, _ev) in replayed.items():
        read = read_topics(out_bag, ('/tf', '/tf_static', '/floor/plane'))
        static = [(t.header.frame_id, t.child_frame_id) for m in read['/tf_static'] for t in m.msg.transforms]
        assert static == [('camera_depth_optical_frame', 'fisheye_optical_frame')], (name, static)
        tf_stamps = sorted(stamp_to_ns(t.header.stamp) for m in read['/tf'] for t in m.msg.transforms)
        assert tf_stamps == sorted(m.stamp_ns for m in read['/floor/plane']), name
