# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Score one case: a recorded replay (output bag) against the ground truth in its input bag.

    evaluation = evaluate_case(input_bag,
                               output_bag)   # CaseEvaluation; a score that cannot be made is n/a

The demo's report, the regression test and the benchmarks all score through this. Floor P/R
(scoring.floor) over /floor/expanded_mask; A1 and A2 from the recorded /floor/depth_mask,
/floor/plane and expanded mask, AR = mean A2 / mean A1; the true visible floor area (the truth mask
on the simulator's true plane, /ground_truth/floor_plane) and A2's share of it; sectors
(scoring.sectors) over /guidance/sectors; the grid IoU of /free_space/grid with the simulator's
walkable cells (the case's scene rebuilt from the seed the input bag names); doors (scoring.doors)
over /doors/poses. A score the bag has no truth for is NaN / None, and `notes` says why.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from dataclasses import field
import math
from pathlib import Path
from typing import TypeVar

from guidance_nodes import topics
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagInfo
from guidance_nodes.bag_reading import BagMessage
from guidance_nodes.bag_reading import by_stamp
from guidance_nodes.bag_reading import read_topics
from guidance_nodes.geometry.camera_models import depth_model
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import plane_from_footprint
from guidance_nodes.rig import load_rig
from guidance_nodes.rig import Rig
from guidance_nodes.rig import with_extrinsics
from guidance_nodes.scoring import doors as door_scores
from guidance_nodes.scoring import floor as floor_scores
from guidance_nodes.scoring import sectors as sector_scores
from guidance_nodes.sim.bag_writer import rendered_extrinsics
from guidance_nodes.sim.bag_writer import TRUTH_FLOOR_PLANE
from guidance_nodes.stamp_pairing import seconds_to_ns
from guidance_nodes.stamp_pairing import StampCache
from msg_adapters import image_to_array
from msg_adapters import occupancy_to_grid
from msg_adapters import pose_array_to_matrices
from msg_adapters import transform_to_matrix
import numpy as np

# A depth output (plane, depth mask) belongs to the fisheye capture stamped within this of it:
# the nodes' default pair_tolerance_s, fixed here so that the measure does not move with them.
PAIR_TOLERANCE_S = 0.04
SIM_CASE_KEY = 'guidance_sim.case'     # metadata.yaml custom_data of a simulated bag
EVALUATED_TOPICS = (topics.FLOOR_EXPANDED_MASK, topics.FLOOR_DEPTH_MASK, topics.FLOOR_PLANE,
                    topics.GUIDANCE_SECTORS, topics.GUIDANCE_COMMAND, topics.DOOR_POSES,
                    topics.FREE_SPACE_GRID)
T = TypeVar('T')


@dataclass
class CaseEvaluation:
    case: str
    captures: int = 0                        # fisheye frames in the input bag
    floor: floor_scores.FloorScore | None = None
    floor_frames: dict[int, floor_scores.FloorScore] = field(default_factory=dict)
    area_ratio: float = math.nan             # mean A2 / mean A1
    a1_m2: float = math.nan
    a2_m2: float = math.nan
    # mean true visible floor area (truth mask on the true plane)
    a2_truth_m2: float = math.nan
    # A2 over the true A2, summed over the truth captures (none: A2 0)
    a2_share: float = math.nan
    sector_share: float = math.nan           # bins equal to the truth's, over every true sector
    sector_matches: int = 0                  # sectors whose bin equals the truth's
    sector_total: int = 0                    # 5 per true frame (an unanswered frame: 5 misses)
    sector_score: sector_scores.SectorScore | None = None   # over the paired frames
    # mean IoU of /free_space/grid's free cells with the walkable cells
    grid_iou: float = math.nan
    grid_ious: dict[int, float] = field(default_factory=dict)   # by stamp
    doors: door_scores.DoorScore | None = None
    false_doors: int | None = None
    doors_detected: int = 0                  # door poses over all frames
    # per true door: captures to found
    door_delays: list[door_scores.DoorDelay] = field(default_factory=list)
    commands: list[str] = field(default_factory=list)
    # true stamps without /guidance/sectors
    missing_answers: list[int] = field(default_factory=list)
    notes: dict[str, str] = field(default_factory=dict)        # score -> why it is n/a


def evaluate_case(input_bag: Path, output_bag: Path, *, rig_file: Path | None = None,
                  recorded: Mapping[str, list[BagMessage]] | None = None) -> CaseEvaluation:
    """
    Every score that can be computed for one case; the rest explained in notes.

    recorded: the output bag's messages if already read (read_topics with EVALUATED_TOPICS at
    least).
    """
    input_bag, output_bag = Path(input_bag), Path(output_bag)
    info = bag_info(input_bag)
    ev = CaseEvaluation(case=input_bag.name)
    ev.captures = info.count(topics.FISHEYE_IMAGE) or info.count(topics.FISHEYE_COMPRESSED)
    truth = {t: by_stamp(m) for t, m in read_topics(input_bag, topics.TRUTH_TOPICS
                                                    + (TRUTH_FLOOR_PLANE,)).items()}
    out_messages = recorded if recorded is not None else read_topics(output_bag, EVALUATED_TOPICS)
    out = {t: by_stamp(out_messages[t]) for t in EVALUATED_TOPICS}
    ev.commands = [m.msg.data for m in out_messages[topics.GUIDANCE_COMMAND]]
    rig = load_rig(rig_file or (output_bag / 'rig.yaml' if (output_bag / 'rig.yaml').is_file()
                                else input_bag / 'rig.yaml'))
    _floor(ev, truth, out, rig, _rendered_rig(input_bag, rig))
    _sectors(ev, truth, out)
    _grid_iou(ev, info, out, _rendered_rig(input_bag, rig))
    _doors(ev, truth, out)
    return ev


def _rendered_rig(input_bag: Path, rig: Rig) -> Rig:
    """
    Return the rig a simulated bag was rendered with.

    A calibration case's rig.yaml is off it on purpose.
    """
    rendered = rendered_extrinsics(input_bag)
    return rig if rendered is None else with_extrinsics(rig, *rendered)


def stamp_cache(items: Mapping[int, T]) -> StampCache[T]:
    """Put items by stamp in a StampCache that finds the nearest within PAIR_TOLERANCE_S."""
    cache: StampCache[T] = StampCache(seconds_to_ns(PAIR_TOLERANCE_S), capacity=len(items) + 1)
    for stamp in sorted(items):
        cache.put(stamp, items[stamp])
    return cache


def _floor(ev: CaseEvaluation, truth: dict, out: dict, rig: Rig, rendered: Rig) -> None:
    expanded = {s: image_to_array(m) > 127 for s, m in out[topics.FLOOR_EXPANDED_MASK].items()}
    areas = _areas(out, expanded, rig)
    ev.a1_m2, ev.a2_m2 = _mean_areas(areas)
    ev.area_ratio = ev.a2_m2 / ev.a1_m2 if ev.a1_m2 > 0 else math.nan
    truth_masks = {s: floor_scores.as_mask(image_to_array(m)) for s,
                   m in truth[topics.TRUTH_FLOOR_MASK].items()}
    if not truth_masks:
        ev.notes['floor'] = f'no {topics.TRUTH_FLOOR_MASK} in the bag'
        return
    _truth_area(ev, truth_masks, truth[TRUTH_FLOOR_PLANE], areas, rendered)
    result = floor_scores.score_bag(None, expanded, truth=truth_masks)
    ev.floor, ev.floor_frames = result.case, result.frames
    if result.missing:
        ev.notes['floor'] = (
            f'{len(result.missing)} truth frames had no expanded mask (scored as R = 0)'
        )


def _areas(out: dict, expanded: dict[int, np.ndarray], rig: Rig) -> dict[int, tuple[float, float]]:
    """
    Return the floor areas A1 (depth) and A2 (expanded) in m^2 by fisheye stamp.

    {fisheye stamp: (A1 depth floor, A2 expanded floor)} over the captures with a plane.
    """
    planes = stamp_cache({s: plane_from_footprint(transform_to_matrix(m)) for s,
                          m in out[topics.FLOOR_PLANE].items()})
    depth_masks = out[topics.FLOOR_DEPTH_MASK]
    dmodel, fmodel = depth_model(rig.depth), fisheye_model(rig.fisheye)
    areas = {}
    for stamp, mask in expanded.items():
        found = planes.nearest(stamp)   # unpaired rigs: the nearest depth capture
        if found is None or found[0] not in depth_masks:
            continue
        depth_stamp, plane = found
        areas[stamp] = (
            floor_scores.depth_floor_area_m2(
                image_to_array(depth_masks[depth_stamp]) > 127, dmodel, plane
            ),
            floor_scores.expanded_floor_area_m2(
                mask, fmodel, plane.transformed(rig.T_fisheye_depth)
            ),
        )
    return areas


def _mean_areas(areas: dict[int, tuple[float, float]]) -> tuple[float, float]:
    """Mean A1 and mean A2 over the captures with a plane (NaN, NaN without any)."""
    if not areas:
        return math.nan, math.nan
    a1, a2 = zip(*areas.values())
    return float(np.mean(a1)), float(np.mean(a2))


def _truth_area(ev: CaseEvaluation, truth_masks: dict[int, np.ndarray], true_planes: dict,
                areas: dict,
                rendered: Rig) -> None:
    """
    Return the true visible floor area of each truth capture and A2's share of it.

    The area is the capture's mask on the true plane (rig as rendered); the share is over all of
    them (a capture without a plane counts A2 = 0).
    """
    planes = stamp_cache({s: plane_from_footprint(transform_to_matrix(m)) for s,
                          m in true_planes.items()})
    fmodel = fisheye_model(rendered.fisheye)
    true_a2, got_a2 = [], []
    for stamp, mask in truth_masks.items():
        found = planes.nearest(stamp)
        if found is None:
            continue
        plane_fisheye = found[1].transformed(rendered.T_fisheye_depth)
        true_a2.append(floor_scores.expanded_floor_area_m2(mask, fmodel, plane_fisheye))
        got_a2.append(areas.get(stamp, (0.0, 0.0))[1])
    if not true_a2:
        ev.notes['true A2'] = f'no {TRUTH_FLOOR_PLANE} in the bag'
        return
    ev.a2_truth_m2 = float(np.mean(true_a2))
    ev.a2_share = float(np.sum(got_a2) / np.sum(true_a2)) if np.sum(true_a2) > 0 else math.nan


def _sectors(ev: CaseEvaluation, truth: dict, out: dict) -> None:
    true = {s: np.asarray(m.ranges, float) for s, m in truth[topics.TRUTH_SECTORS].items()}
    got = {s: np.asarray(m.ranges, float) for s, m in out[topics.GUIDANCE_SECTORS].items()}
    if not true:
        ev.notes['sectors'] = f'no {topics.TRUTH_SECTORS} in the bag'
        return
    paired = sorted(set(true) & set(got))
    ev.missing_answers = sorted(set(true) - set(got))
    if paired:
        ev.sector_score = sector_scores.sector_bin_agreement(np.array([got[s] for s in paired]),
                                                             np.array([true[s] for s in paired]))
        ev.sector_matches = ev.sector_score.matches
    ev.sector_total = 5 * len(true)
    ev.sector_share = ev.sector_matches / ev.sector_total


def _grid_iou(ev: CaseEvaluation, info: BagInfo, out: dict, rig: Rig) -> None:
    """
    Return the mean over the grids of their IoU with the simulated scene's walkable cells.

    The rig is as rendered.
    """
    case = info.custom_data.get(SIM_CASE_KEY)
    grids = out[topics.FREE_SPACE_GRID]
    if not case or not grids:
        ev.notes['grid IoU'] = (f'needs {topics.FREE_SPACE_GRID} and a simulated input bag '
                                f'(custom_data {SIM_CASE_KEY})')
        return
    walkable = sector_scores.WalkableTruth(case, rig)
    for stamp, grid in sorted(grids.items()):
        cells, resolution_m, origin_xy = occupancy_to_grid(grid)
        ev.grid_ious[stamp] = sector_scores.grid_iou(cells, resolution_m, origin_xy, walkable,
                                                     stamp)
    ious = [v for v in ev.grid_ious.values() if not math.isnan(v)]
    ev.grid_iou = float(np.mean(ious)) if ious else math.nan


def _doors(ev: CaseEvaluation, truth: dict, out: dict) -> None:
    """
    Score detections on /doors/poses against /ground_truth/doors, frame by frame (by stamp).

    Only verified detections are outputs, so they stand for the hypotheses too: Hd is then the
    share of doors in view that were found, and Dd is 1 by construction (not reported).
    """
    detections = {s: list(pose_array_to_matrices(m)) for s, m in out[topics.DOOR_POSES].items()}
    ev.doors_detected = sum(len(d) for d in detections.values())
    if not truth[topics.TRUTH_DOORS]:
        ev.notes['doors'] = f'no {topics.TRUTH_DOORS} in the bag'
        return
    true_doors = {}
    for msg in truth[topics.TRUTH_DOORS].values():
        stamp = door_scores.marker_stamp_ns(msg)
        if stamp is not None:   # an empty array has no stamp of its own: left out
            true_doors[stamp] = door_scores.marker_poses(msg)
    frames = [door_scores.score_frame(true_doors.get(s, []), detections.get(s, []),
                                      detections.get(s, []))
              for s in sorted(set(true_doors) | set(detections))]
    ev.doors = door_scores.total(frames)
    ev.false_doors = ev.doors.false_doors
    # every capture
    captures = sorted(set(truth[topics.TRUTH_FLOOR_MASK]) | set(true_doors) | set(detections))
    ev.door_delays = door_scores.confirmation_delays(captures,
                                                     [true_doors.get(s, []) for s in captures],
                                                     [detections.get(s, []) for s in captures])
