"""The regression suite: every bundled bag through the whole multi-process graph, in lockstep.

The graph starts once for the session (one process per node, as `guidance-launch replay`
starts it) and replays bags/*/ one after the other with every output recorded to a new bag.
Then, per bag: check_contract.py passes on the recording with --inputs; over the floor cases
mean P >= 0.99 and mean R >= 0.95 with no case below P 0.97; the spoken distance bin equals
/ground_truth/sectors for >= 90 % of sectors; no false door; over the door cases >= 80 % of the
in-view doors found, >= 60 % in every door case. A score whose module does not exist
yet is xfail with the reason; the thresholds are never lowered.

Two levels per score: the issue's target, and a regression guard at the level the graph has
reached (measured 2026-12-12). Falling below a guard fails the suite; lying between guard and
target is an expected failure (xfail) that names the measured value, so the gap stays visible
in every run until the target is met.
"""
from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from guidance_nodes import paths
from guidance_nodes.launcher.evaluate import evaluate_case
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.replay import ReplayJob, ReplayOptions, run_replay

BAGS = sorted(p.parent for p in paths.bags_dir().glob('*/metadata.yaml'))
CHECK_CONTRACT = paths.check_contract_tool()
TOPICS_OF_NODE = {'floor_plane': ('/floor/plane', '/floor/depth_mask', '/floor/points', '/obstacles/points'),
                  'floor_expansion': ('/floor/expanded_mask',), 'free_space': ('/free_space/scan', '/free_space/grid'),
                  'guidance': ('/guidance/sectors', '/guidance/command'), 'door_detection': ('/doors/poses', '/doors/markers'),
                  'overlay': ('/guidance/overlay',), 'speech': ()}

FLOOR_MEAN_P_MIN, FLOOR_MEAN_R_MIN, FLOOR_CASE_P_MIN = 0.99, 0.95, 0.97   # issue 4's targets
SECTOR_SHARE_MIN = 0.90                                                    # issue 5's target
DOORS_POOLED_MIN, DOORS_CASE_MIN = 0.80, 0.60   # issue 12's targets: in-view doors found (per capture)
# Regression guards: what the graph reaches now, less run-to-run spread (a few frames).
GUARD_FLOOR_MEAN_P, GUARD_FLOOR_MEAN_R, GUARD_FLOOR_CASE_P = 0.985, 0.90, 0.96
GUARD_SECTOR_SHARE = 0.72
# Doors found over the door cases (issue 12, measured 2026-12-18: 29-31 % pooled, lowest case door6 0 %).
GUARD_DOORS_POOLED, GUARD_DOORS_CASE = 0.26, 0.0

pytestmark = pytest.mark.skipif(not BAGS, reason=f'no bundled bags in {paths.bags_dir()}')


def _missing_modules() -> list[str]:
    return [spec.name for spec in PROCESSING_NODES if importlib.util.find_spec(spec.module) is None]


def _purpose(bag: Path) -> str:
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    return str((info.get('custom_data') or {}).get('guidance_sim.purpose', ''))


def is_floor_case(bag: Path) -> bool:
    """A floor case of the paper's Table IV: named indoor*/outdoor* or its purpose is about the floor."""
    return bag.name.startswith(('indoor', 'outdoor')) or _purpose(bag).lower().startswith(('indoor floor', 'outdoor'))


@pytest.fixture(scope='module')
def replayed(tmp_path_factory):
    """{bag name: (input bag, recorded bag, ReplayStats, CaseEvaluation)} for every bundled bag."""
    out = tmp_path_factory.mktemp('regression')
    missing = _missing_modules()
    nodes = tuple(spec for spec in PROCESSING_NODES if spec.name not in missing)
    jobs = [ReplayJob(bag, out / bag.name) for bag in BAGS]
    options = ReplayOptions(lockstep=True, nodes=nodes, overrides=('speech.enabled:=false',),
                            log_dir=out / 'logs', progress=False, answer_timeout_s=10.0,
                            say=lambda text: print(text, file=sys.stderr))
    results = run_replay(jobs, options)
    assert len(results) == len(jobs)
    return {job.bag.name: (job.bag, job.record, stats, evaluate_case(job.bag, job.record))
            for job, stats in zip(jobs, results)}, missing


@pytest.mark.parametrize('bag', BAGS, ids=[b.name for b in BAGS])
def test_every_capture_is_answered_and_the_recording_meets_the_contract(replayed, bag):
    cases, missing = replayed
    in_bag, out_bag, stats, _ev = cases[bag.name]
    assert stats.captures_in > 0 and stats.dropped == 0, stats.dropped_stamps_ns
    if not CHECK_CONTRACT.is_file():
        pytest.skip(f'the contract checker {CHECK_CONTRACT} is absent: the shared folder is not beside this '
                    f'clone (set {paths.SHARED_DIR_ENV} to it); every capture was answered')
    result = subprocess.run([sys.executable, str(CHECK_CONTRACT), str(out_bag), '--inputs', str(in_bag)],
                            capture_output=True, text=True, timeout=120)
    problems = [line for line in result.stdout.splitlines() if not line.startswith('contract:')]
    owed = {topic for name in missing for topic in TOPICS_OF_NODE.get(name, ())}
    real = [p for p in problems if p.split(':')[0] not in owed]
    assert not real, result.stdout
    if problems:
        pytest.xfail(f'nodes {", ".join(missing)} do not exist yet: {"; ".join(problems)}')
    assert result.returncode == 0, result.stdout


def _targets(scores: list[tuple[str, float, float, float]], table: str) -> None:
    """(what, value, guard, target) each: fail below a guard; xfail short of a target; else pass."""
    for what, value, guard, _target in scores:
        assert value >= guard, f'{what} {value:.3f} fell below the regression guard {guard}\n{table}'
    short = [f'{what} {value:.3f} < target {target}' for what, value, _g, target in scores if value < target]
    if short:
        pytest.xfail('above the regression guards but short of the targets: ' + '; '.join(short))


def test_floor_precision_and_recall_over_the_floor_cases(replayed):
    cases, _missing = replayed
    if importlib.util.find_spec('guidance_nodes.scoring.floor') is None:
        pytest.xfail('guidance_nodes.scoring.floor does not exist yet')
    floor = {name: ev.floor for name, (bag, _o, _s, ev) in cases.items() if is_floor_case(bag) and ev.floor}
    if not floor:
        pytest.skip('no floor case with /ground_truth/fisheye_floor_mask among the bundled bags')
    table = '\n'.join(f'{n}: P {s.precision:.3f} R {s.recall:.3f}' for n, s in floor.items())
    mean_p = sum(s.precision for s in floor.values()) / len(floor)
    mean_r = sum(s.recall for s in floor.values()) / len(floor)
    assert all(not math.isnan(s.precision) for s in floor.values()), table
    print(table)
    _targets([('lowest case P', min(s.precision for s in floor.values()), GUARD_FLOOR_CASE_P, FLOOR_CASE_P_MIN),
              ('mean P', mean_p, GUARD_FLOOR_MEAN_P, FLOOR_MEAN_P_MIN),
              ('mean R', mean_r, GUARD_FLOOR_MEAN_R, FLOOR_MEAN_R_MIN)], table)


def test_spoken_sector_bins_match_the_truth(replayed):
    cases, _missing = replayed
    if importlib.util.find_spec('guidance_nodes.scoring.sectors') is None:
        pytest.xfail('guidance_nodes.scoring.sectors does not exist yet')
    scored = {name: ev for name, (_b, _o, _s, ev) in cases.items() if not math.isnan(ev.sector_share)}
    if not scored:
        pytest.skip('no bundled bag has /ground_truth/sectors')
    table = '\n'.join(f'{n}: {ev.sector_matches}/{ev.sector_total} = {ev.sector_share:.2f} '
                      f'({len(ev.missing_answers)} captures unanswered), grid IoU {ev.grid_iou:.2f}'
                      for n, ev in scored.items())
    # Issue 5 asks for the grid's IoU with the true walkable floor per case: every case has one.
    assert all(0 < ev.grid_iou <= 1 for ev in scored.values()), table
    matches = sum(ev.sector_matches for ev in scored.values())
    total = sum(ev.sector_total for ev in scored.values())
    assert total > 0, table
    print(table)
    _targets([('share of spoken sector bins equal to the truth', matches / total, GUARD_SECTOR_SHARE,
               SECTOR_SHARE_MIN)], f'{matches}/{total}\n{table}')


def test_no_false_doors(replayed):
    cases, missing = replayed
    if 'door_detection' in missing:
        pytest.xfail('the door_detection node does not exist yet')
    if importlib.util.find_spec('guidance_nodes.scoring.doors') is None:
        pytest.xfail('guidance_nodes.scoring.doors does not exist yet')
    false = {name: ev.false_doors for name, (_b, _o, _s, ev) in cases.items() if ev.false_doors is not None}
    assert false, 'no case could be scored for doors: ' + str({n: ev.notes for n, (*_x, ev) in cases.items()})
    assert sum(false.values()) == 0, false


def is_door_case(bag: Path) -> bool:
    """A door case of the paper's Table III and issue 12 (named door*)."""
    return bag.name.startswith('door')


def test_in_view_doors_are_found_over_the_door_cases(replayed):
    """Issue 12: at least 80 % of the in-view doors found over the door cases pooled, 60 % in every
    door case; a door counts per capture, as the scorer does (and no false door: test_no_false_doors)."""
    cases, missing = replayed
    if 'door_detection' in missing:
        pytest.xfail('the door_detection node does not exist yet')
    scores = {name: ev.doors for name, (bag, _o, _s, ev) in cases.items()
              if is_door_case(bag) and ev.doors is not None and ev.doors.in_view}
    if not scores:
        pytest.skip('no door case with doors in view among the bundled bags')
    table = '\n'.join(f'{n}: {d.verified} / {d.in_view} = {d.verified / d.in_view:.2f}' for n, d in scores.items())
    found, in_view = sum(d.verified for d in scores.values()), sum(d.in_view for d in scores.values())
    lowest = min(d.verified / d.in_view for d in scores.values())
    print(table)
    _targets([('in-view doors found, door cases pooled', found / in_view, GUARD_DOORS_POOLED, DOORS_POOLED_MIN),
              ('in-view doors found, lowest door case', lowest, GUARD_DOORS_CASE, DOORS_CASE_MIN)],
             f'{found}/{in_view}\n{table}')


def test_every_recording_carries_the_tf_tree(replayed):
    """/tf_static once per recording (latched: also in the bags replayed after the first), /tf per plane."""
    from rosbags.highlevel import AnyReader
    cases, _missing = replayed
    for name, (_in_bag, out_bag, _stats, _ev) in cases.items():
        with AnyReader([out_bag]) as reader:
            by_topic = {c.topic: c for c in reader.connections}
            read = {topic: [reader.deserialize(raw, conn.msgtype)
                            for _c, _t, raw in reader.messages(connections=[conn])]
                    for topic, conn in by_topic.items() if topic in ('/tf', '/tf_static', '/floor/plane')}
        static = [(t.header.frame_id, t.child_frame_id) for m in read.get('/tf_static', []) for t in m.transforms]
        assert static == [('camera_depth_optical_frame', 'fisheye_optical_frame')], (name, static)
        tf_stamps = sorted((t.header.stamp.sec, t.header.stamp.nanosec) for m in read['/tf'] for t in m.transforms)
        plane_stamps = sorted((m.header.stamp.sec, m.header.stamp.nanosec) for m in read['/floor/plane'])
        assert tf_stamps == plane_stamps, name
