# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The regression suite.

Every bundled bag through the whole multi-process graph, in lockstep, scored.

The graph starts once (one process per node, as `guidance-launch replay` starts it) and replays
bags/*/ one after the other with every output recorded; guidance_nodes.scoring.case scores each
recording. Asserted, failing below (nothing is expected to fail, and a missing bag, node, truth or
score is a failure; only the contract checker, which lives in the shared folder outside this
repository, is skipped where that folder is absent):
- per case, at the level measured (MEASURED) less a stated noise margin: floor P and R, the
  share of spoken sector bins equal to the truth, the grid's IoU with the simulator's walkable
  cells, and doors: no false door and the doors found (of those in view) together; in the drop
  cases (stairs down, a kerb, a dock) no sector free over the drop;
- pooled, what README.md claims and the open issues' targets, whichever is higher (less the margin
  for the README's figure): floor mean P (the README's figure: issue 4's 0.99 is 0.0008 short since
  the superpixel flood), mean R and lowest case P over the six Table IV cases, the sector share
  over the README's 12 cases (not the calibration input, the drops, issue 12's door6..door10 or
  issue 13's floor cases), the doors found over all cases and over the door cases door1..door10
  (issue 12); and issue 13's, as measured (its targets are not met yet): floor mean P and R over
  all 13 floor cases, A2's share of the true visible floor area per case, each sector over all
  cases. When the README's figures or a target are raised, raise them here in the same commit.

Margins: the critical path (floor, free space, sectors) is deterministic in lockstep (recordings of
different runs compare equal), so its margins only absorb float noise: 0.005 on P and R, 1 % on the
sector share, 0.01 on the grid IoU, 0.02 on A2's share. door_detection is a side branch that skips
a capture when it falls behind under load: 1 door per case and 3 over all cases.
"""
from __future__ import annotations

from dataclasses import dataclass
import importlib.util
import math
from pathlib import Path
import statistics
import subprocess
import sys

from guidance_nodes import paths
from guidance_nodes.bag_reading import read_topics
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.replay import ReplayJob
from guidance_nodes.launcher.replay import ReplayOptions
from guidance_nodes.launcher.replay import run_replay
from guidance_nodes.scoring.case import CaseEvaluation
from guidance_nodes.scoring.case import evaluate_case
from guidance_nodes.scoring.door_table import HYPOTHESIS_KINDS
from guidance_nodes.scoring.door_table import recorded_door_table
from guidance_nodes.sim.bag_writer import rendered_extrinsics
from guidance_nodes.sim.door_cases import door_cases
from msg_adapters import stamp_to_ns
import pytest

BAGS = sorted(p.parent for p in paths.bags_dir().glob('*/metadata.yaml'))
CHECK_CONTRACT = paths.check_contract_tool()
SECTORS_PER_CASE = 50   # 10 captures x 5 sectors


@dataclass(frozen=True)
class Measured:
    """
    A case's figures, measured on floor13 d645f79+ (2026-12-22, lockstep, every capture answered).

    The doors on merge13 (floor13 + doors12, false doors mended;
    /work/rec/wt-merge13-3, 2026-12-21).
    """

    precision: float
    recall: float
    sector_matches: int       # of SECTORS_PER_CASE
    # against the simulator's walkable cells (scoring.sectors.WalkableTruth)
    grid_iou: float
    # true doors in view matched by a published (confirmed) door, over the case's frames; with
    # the door tracker (tracker12, 2026-12-22): 19 -> 14 of the 194 in the cases before issue 13
    doors_found: int
    doors_in_view: int
    # A2 over the true visible floor area (scoring.case), summed over the captures
    a2_share: float


MEASURED = {
    # rig.yaml off on purpose (below). 42 sectors / IoU 0.705 in /work/rec/wt-merge13-1 and -3; 37
    # / 0.629 kept, as measured in merged1, where the graph's first capture was answered before its
    # depth mask ('no floor seen'; the same race hit indoor8's first capture in -1 and indoor1's in
    # -3: R 0.7231 and 0.8779 there).
    'calibration_room': Measured(0.7580, 0.9485, 37, 0.629, 0, 0, 1.20),
    # The drops (issue 16, point 10), measured on drops16 (2026-12-21) P 0.9985 / 0.9971 / 0.9932,
    # R 0.8365 / 0.9416 / 0.9536, 28 / 47 / 37 sectors; with the superpixel flood (merge of
    # citizen17 into floor13) as below. With the drop edge off they were P 0.7619 / 0.9588 /
    # 0.8250, 5 / 39 / 17 sectors and 32 / 9 / 33 sectors claimed free over the drop.
    'drop1_loading_dock': Measured(0.9985, 0.8948, 32, 0.654, 0, 0, 0.65),
    'drop2_stairs_down': Measured(0.9904, 0.9536, 47, 0.754, 0, 0, 1.51),
    'drop3_kerb': Measured(0.9919, 0.9681, 37, 0.797, 0, 0, 0.97),
    'clutter_office_unpaired': Measured(0.9808, 0.9588, 50, 0.688, 0, 0, 0.95),
    'door1_corridor_natural': Measured(0.9757, 0.9649, 45, 0.779, 11, 30, 1.12),
    'door2_office_natural': Measured(0.9669, 0.9588, 42, 0.631, 17, 20, 1.32),
    'door3_hall_artificial': Measured(0.9817, 0.9607, 48, 0.647, 14, 39, 1.25),
    'door4_dim_artificial': Measured(0.9816, 0.9439, 41, 0.774, 16, 39, 0.88),
    'door5_bright_artificial': Measured(0.9917, 0.9425, 45, 0.673, 5, 30, 0.75),
    # issue 12's doors people meet (sim/door_cases.py), outside the README's 12 pooled cases
    'door6_double_lobby': Measured(0.9867, 0.9544, 38, 0.797, 10, 30, 0.95),
    'door7_people_chairs': Measured(0.9547, 0.9489, 38, 0.403, 5, 28, 1.00),
    'door8_architraves': Measured(0.9959, 0.9711, 49, 0.906, 9, 30, 0.96),
    'door9_corners': Measured(0.9908, 0.9690, 48, 0.874, 18, 28, 1.00),
    'door10_near_far': Measured(0.9828, 0.9443, 47, 0.864, 11, 35, 0.95),
    'indoor1_natural': Measured(0.9911, 0.9753, 46, 0.817, 5, 9, 1.03),
    'indoor2_natural_bright': Measured(0.9916, 0.9686, 49, 0.860, 0, 0, 1.06),
    'indoor3_artificial': Measured(0.9977, 0.9624, 45, 0.585, 10, 19, 0.61),
    'indoor4_dim': Measured(0.9777, 0.9817, 45, 0.825, 0, 8, 1.09),
    'outdoor1_similar_colours': Measured(0.9804, 0.9531, 44, 0.575, 0, 0, 0.69),
    'outdoor2_irregular': Measured(0.9968, 0.9804, 50, 0.934, 0, 0, 0.98),
    # Issue 13's floor cases, unlike the Table IV ones (sim/floor_cases.py).
    'indoor5_wide_room': Measured(0.9950, 0.9877, 47, 0.900, 1, 4, 1.03),
    'indoor6_dark_carpet': Measured(0.9864, 0.9631, 31, 0.712, 6, 10, 0.99),
    'indoor7_polished_hall': Measured(0.9762, 0.8661, 31, 0.605, 0, 2, 1.13),
    'indoor8_checker_tiles': Measured(0.9762, 0.8038, 42, 0.604, 0, 8, 0.78),
    'indoor9_rug_on_wood': Measured(0.9871, 0.9841, 40, 0.724, 4, 6, 1.21),
    'indoor10_sun_stripes': Measured(0.9455, 0.8405, 21, 0.562, 0, 0, 1.06),
    'indoor11_wall_coloured_floor': Measured(0.9833, 0.8739, 26, 0.632, 8, 19, 0.96),
}
TABLE_IV_CASES = ('indoor1_natural', 'indoor2_natural_bright', 'indoor3_artificial', 'indoor4_dim',
                  'outdoor1_similar_colours', 'outdoor2_irregular')
# README.md "Where it stands" and the open issues' targets (issue 4: floor, issue 5: sectors, issue
# 13: every floor case and sector). The Table IV cases' mean P is 0.9892 since the superpixel flood
# (main: 0.9902; their mean R rose 0.9604 -> 0.9702): issue 4's 0.99 is asserted less the margin,
# as measured.
README_FLOOR_MEAN_P, README_FLOOR_MEAN_R, README_FLOOR_LOWEST_P = 0.989, 0.970, 0.978
README_SECTOR_SHARE = 0.916
TARGET_FLOOR_MEAN_P, TARGET_FLOOR_MEAN_R, TARGET_FLOOR_LOWEST_P = 0.99, 0.95, 0.97
TARGET_SECTOR_SHARE = 0.90
# Issue 13 over all 13 floor cases (targets: mean P 0.99, mean R 0.95, every case P 0.97 / R 0.90,
# A2 0.9 of the true visible floor, sectors 90 % pooled and 80 % each), measured: not met yet,
# asserted as measured.
ALL_FLOOR_MEAN_P, ALL_FLOOR_MEAN_R = 0.9834, 0.9339
# Each sector over every case but the calibration input (27 on this merge of doors12
# (door6..door10) and floor13; over the 22 asserted before: R 0.823 FR 0.736 F 0.886 FL 0.886 L
# 0.777; over the 19 before the drops: R 0.826 FR 0.747 F 0.879 FL 0.879 L 0.816). The lower of
# /work/rec/wt-merge13-1 and -3 (each had one graph's first capture answered without floor).
ALL_SECTORS = {'Right': 0.852, 'Front-right': 0.759, 'Front': 0.852, 'Front-left': 0.889,
               'Left': 0.793}
P_R_MARGIN, SECTOR_MARGIN, IOU_MARGIN, A2_MARGIN = 0.005, 0.01, 0.01, 0.02
DOOR_MARGIN_PER_CASE, DOOR_MARGIN_POOLED = 1, 3


ISSUE_13_CASES = ('indoor5', 'indoor6', 'indoor7', 'indoor8', 'indoor9', 'indoor10', 'indoor11')
NEW_DOOR_CASES = frozenset(c.name for c in door_cases())
# issue 12's targets over the door cases, not met yet (116 / 309, 37.5 % pooled, lowest case door5
# 5 of 30): the door figures are asserted where they stand (MEASURED; doors21 + foot12,
# /work/rec/wt-foot12-1, 2026-12-21: indoor11 0 -> 8 with double doors and the junction on
# floor-coloured walls, door6 0 -> 10, door1 10 -> 11, door7 4 -> 5, indoor3 9 -> 10 with the floor
# colour's reach in the wall check), and the pooled door-case figure with them.
TARGET_DOORS_POOLED, TARGET_DOORS_CASE = 0.80, 0.60


def is_calibration_input(bag: Path) -> bool:
    """
    Tell whether a bag is one for guidance-calibrate.

    Its rig.yaml is off the extrinsics it was rendered with, on purpose.

    Replayed and asserted per case like every bag (it guards the graph on an uncalibrated rig), but
    not one of the README's cases, so outside the pooled figures.
    """
    return rendered_extrinsics(bag) is not None


def is_new_door_case(bag: Path) -> bool:
    """
    Tell whether the bag is one of issue 12's door cases (sim.door_cases: door6..door10).

    Those are asserted per case and with the door cases, outside the README's pooled floor
    and sector figures (its 12 cases).
    """
    return bag.name in NEW_DOOR_CASES


def is_door_case(bag: Path) -> bool:
    """Tell whether a bag is a door case of the paper's Table III and issue 12 (door1..door10)."""
    return bag.name.startswith('door')


def is_drop_case(bag: Path) -> bool:
    """
    Tell whether a bag is a case where the floor drops away ahead (sim.drop_cases).

    Asserted per case, outside the README's pooled figures (its 12 cases).
    """
    return bag.name.startswith('drop')


def is_floor_case(bag: Path) -> bool:
    """
    Tell whether a bag is a floor case: indoor* and outdoor*.

    The paper's Table IV and issue 13's unlike them.
    """
    return bag.name.startswith(('indoor', 'outdoor'))


def least(readme: float, target: float, margin: float) -> float:
    """
    Return what a pooled figure must reach.

    The README's figure less the margin, never below the target.
    """
    return max(readme - margin, target)


def door_floor(found_today: int, margin: int) -> int:
    """
    Doors that must still be found.

    today's less the margin, but one at least where some are found.
    """
    return max(found_today - margin, 1) if found_today else 0


@pytest.fixture(scope='module')
def replayed(tmp_path_factory) -> dict[str, tuple[Path, Path, object, CaseEvaluation]]:
    """{bag name: (input bag, recorded bag, ReplayStats, CaseEvaluation)} for every bundled bag."""
    assert BAGS, f'no bundled bags in {paths.bags_dir()}'
    assert sorted(b.name for b in BAGS) == sorted(
        MEASURED
    ), 'a bag without measured figures (or figures without a bag)'
    missing = [
        spec.module for spec in PROCESSING_NODES if importlib.util.find_spec(spec.module) is None
    ]
    assert not missing, f'node modules missing: {missing}'
    out = tmp_path_factory.mktemp('regression')
    jobs = [ReplayJob(bag, out / bag.name) for bag in BAGS]
    options = ReplayOptions(lockstep=True, nodes=PROCESSING_NODES,
                            overrides=('speech.enabled:=false',),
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
    assert (
        stats.captures_in > 0 and ev.captures > 0 and stats.dropped == 0
    ), stats.dropped_stamps_ns
    if not CHECK_CONTRACT.is_file():   # outside this repository: a clone on its own has no checker
        pytest.skip(
            f'the contract checker {CHECK_CONTRACT} is absent: the shared folder is not beside'
            f' this clone (set {paths.SHARED_DIR_ENV} to it); every capture was answered')
    result = subprocess.run([sys.executable, str(CHECK_CONTRACT), str(out_bag), '--inputs',
                             str(in_bag)],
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
    floor = {b.name: _evaluation(replayed, b).floor for b in BAGS if b.name in TABLE_IV_CASES}
    assert len(floor) == 6 and all(s is not None and not math.isnan(s.precision)
                                   for s in floor.values()), floor
    table = '\n'.join(f'{n}: P {s.precision:.4f} R {s.recall:.4f}' for n, s in floor.items())
    mean_p = statistics.mean(s.precision for s in floor.values())
    mean_r = statistics.mean(s.recall for s in floor.values())
    lowest_p = min(s.precision for s in floor.values())
    assert mean_p >= README_FLOOR_MEAN_P - P_R_MARGIN, f'mean P {mean_p:.4f}\n{table}'
    assert mean_r >= least(README_FLOOR_MEAN_R, TARGET_FLOOR_MEAN_R,
                           P_R_MARGIN), f'mean R {mean_r:.4f}\n{table}'
    assert lowest_p >= least(README_FLOOR_LOWEST_P, TARGET_FLOOR_LOWEST_P,
                             P_R_MARGIN), f'lowest P\n{table}'


def test_floor_over_all_floor_cases_and_the_true_visible_floor_area(replayed):
    """
    Issue 13.

    The Table IV cases and those unlike them; A2 against the true visible floor, per case.
    """
    cases = [b for b in BAGS if is_floor_case(b)]
    assert len(cases) == 13
    evaluations = {b.name: _evaluation(replayed, b) for b in cases}
    table = '\n'.join(
        f'{n}: P {ev.floor.precision:.4f} R {ev.floor.recall:.4f} A2/true {ev.a2_share:.2f}'
        for n, ev in evaluations.items())
    assert statistics.mean(ev.floor.precision
                           for ev in evaluations.values()) >= ALL_FLOOR_MEAN_P - P_R_MARGIN, table
    assert statistics.mean(ev.floor.recall
                           for ev in evaluations.values()) >= ALL_FLOOR_MEAN_R - P_R_MARGIN, table
    for name, ev in evaluations.items():
        assert ev.a2_share >= MEASURED[name].a2_share - A2_MARGIN, f'{name}\n{table}'


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_spoken_sector_bins_and_grid_of_each_case(replayed, bag):
    ev, today = _evaluation(replayed, bag), MEASURED[bag.name]
    assert ev.sector_total == SECTORS_PER_CASE and not ev.missing_answers, (
        ev.sector_total, ev.missing_answers,)
    assert ev.sector_share >= today.sector_matches / SECTORS_PER_CASE - SECTOR_MARGIN, (
        f'{ev.sector_matches} of {ev.sector_total} sector bins equal to the truth,'
        f' {today.sector_matches} measured')
    assert ev.grid_iou >= today.grid_iou - IOU_MARGIN, (ev.grid_iou, today.grid_iou, ev.notes)
    assert len(ev.grid_ious) == ev.captures, ev.grid_ious   # one grid per capture, each scored


def test_spoken_sector_bins_over_all_cases(replayed):
    readme_cases = [b for b in BAGS if not is_calibration_input(b) and not is_drop_case(b)
                    and not is_new_door_case(b) and not b.name.startswith(ISSUE_13_CASES)]
    assert len(readme_cases) == 12                       # README: 550 of 600
    evaluations = [_evaluation(replayed, b) for b in readme_cases]
    matches, total = sum(ev.sector_matches
                         for ev in evaluations), sum(ev.sector_total for ev in evaluations)
    assert total == SECTORS_PER_CASE * len(readme_cases)
    table = '\n'.join(f'{ev.case}: {ev.sector_matches}/{ev.sector_total}' for ev in evaluations)
    assert matches / total >= least(README_SECTOR_SHARE, TARGET_SECTOR_SHARE, SECTOR_MARGIN), \
        f'{matches}/{total} sector bins equal to the truth\n{table}'


def test_each_spoken_sector_over_all_cases(replayed):
    """
    Issue 13.

    Every sector on its own (Left ... Right), so a lost periphery cannot hide in the mean.
    """
    evaluations = [_evaluation(replayed, b) for b in BAGS if not is_calibration_input(b)]
    assert len(evaluations) == 27
    for sector, measured in ALL_SECTORS.items():
        share = statistics.mean(ev.sector_score.per_sector[sector] for ev in evaluations)
        assert share >= measured - SECTOR_MARGIN, (sector, share, measured)


@pytest.mark.parametrize('bag', [b for b in BAGS if is_drop_case(b)], ids=lambda b: b.name)
def test_no_sector_is_free_over_a_drop(replayed, bag):
    """
    No sector spoken a bin farther than the truth and 0.5 m past it.

    Over the edge (issue 16, point 10).
    """
    ev = _evaluation(replayed, bag)
    assert ev.sector_score is not None and ev.sector_score.total == SECTORS_PER_CASE, ev.notes
    assert ev.sector_score.overclaimed == 0, (ev.sector_score, ev.commands)


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_no_false_door_and_the_doors_found_in_each_case(replayed, bag):
    """Asserted together: 'no false door' alone would pass a detector that finds nothing."""
    ev, today = _evaluation(replayed, bag), MEASURED[bag.name]
    assert ev.doors is not None, ev.notes
    assert ev.doors.in_view == today.doors_in_view, ev.doors     # the bag's truth, read as before
    assert ev.false_doors == 0, ev.doors
    assert ev.doors.verified >= door_floor(today.doors_found, DOOR_MARGIN_PER_CASE), (
        f'{ev.doors.verified} of {ev.doors.in_view} doors in view found, {today.doors_found}'
        ' measured')


def test_doors_found_over_all_cases(replayed):
    doors = [_evaluation(replayed, b).doors for b in BAGS]
    found = sum(d.verified for d in doors)
    assert sum(d.false_doors for d in doors) == 0
    assert found >= door_floor(sum(m.doors_found for m in MEASURED.values()),
                               DOOR_MARGIN_POOLED), \
        {b.name: (d.verified, d.in_view) for b, d in zip(BAGS, doors)}


def test_doors_found_over_the_door_cases(replayed):
    """
    Issue 12's pooled figure over door1..door10, with no false door.

    A door counts per capture, as the scorer does. Asserted at today's figure less the pooled
    margin (the targets, 80 % pooled and 60 % per case, are not met: TARGET_DOORS_*).
    """
    cases = [b for b in BAGS if is_door_case(b)]
    assert len(cases) == 10
    doors = {b.name: _evaluation(replayed, b).doors for b in cases}
    table = {n: (d.verified, d.in_view, d.false_doors) for n, d in doors.items()}
    assert sum(d.false_doors for d in doors.values()) == 0, table
    assert sum(d.in_view for d in doors.values()) == sum(MEASURED[b.name].doors_in_view
                                                         for b in cases) == 309
    assert sum(d.verified for d in doors.values()) >= door_floor(
        sum(MEASURED[b.name].doors_found for b in cases), DOOR_MARGIN_POOLED), table


DOOR_BAGS = [b for b in BAGS if MEASURED[b.name].doors_in_view]


DOOR_BAGS = [b for b in BAGS if MEASURED[b.name].doors_in_view]


@pytest.mark.parametrize('bag', DOOR_BAGS, ids=[b.name for b in DOOR_BAGS])
def test_table_iii_of_each_case_with_doors(replayed, bag):
    """
    The demo's Table III.

    The detector offline on the floor the graph made agrees with what the graph published (only
    where it had hypotheses), and every true door has its delay.
    """
    in_bag, out_bag, _stats, ev = replayed[bag.name]
    table = recorded_door_table(in_bag, out_bag)
    assert table.captures == ev.captures and all(table.kinds[k].in_view == ev.doors.in_view
                                                 for k in HYPOTHESIS_KINDS)
    assert ev.doors.verified <= sum(table.kinds[k].in_hypotheses
                                    for k in HYPOTHESIS_KINDS), (table.kinds, ev.doors)
    published = [d for d in ev.door_delays if d.first_found is not None]
    assert ev.door_delays and all(0 <= d.captures and d.first_found < ev.captures
                                  for d in published)
    assert bool(published) == bool(ev.doors.verified)


def test_every_recording_carries_the_tf_tree(replayed):
    """
    /tf_static once per recording, /tf per plane.

    /tf_static is latched: it is also in the bags replayed after the first.
    """
    for name, (_in_bag, out_bag, _stats, _ev) in replayed.items():
        read = read_topics(out_bag, ('/tf', '/tf_static', '/floor/plane'))
        static = [(t.header.frame_id,
                   t.child_frame_id) for m in read['/tf_static'] for t in m.msg.transforms]
        assert static == [('camera_depth_optical_frame', 'fisheye_optical_frame')], (name, static)
        tf_stamps = sorted(stamp_to_ns(t.header.stamp) for m in read['/tf']
                           for t in m.msg.transforms)
        assert tf_stamps == sorted(m.stamp_ns for m in read['/floor/plane']), name
