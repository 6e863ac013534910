"""Score a recorded replay (output bag) against the ground truth in its input bag.

    evaluation = evaluate_case(input_bag, output_bag)   # CaseEvaluation; never raises for a missing score

Floor P/R through guidance_nodes.scoring.floor, AR = A2 / A1 computed here from the recorded
/floor/depth_mask, /floor/plane and /floor/expanded_mask (rays cast onto the plane), sectors
through guidance_nodes.scoring.sectors, doors through guidance_nodes.scoring.doors. Each score
module is imported lazily: when one is missing (or the bag has no truth for it), that score is
None and `notes` says why, so a report shows 'n/a' instead of failing.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from guidance_nodes import topics

AREA_SCALE = 2            # fisheye pixels per working pixel side for A2
MAX_AREA_DISTANCE_M = 20.0
PAIR_TOLERANCE_NS = 40_000_000   # the nodes' pair_tolerance_s


@dataclass
class CaseEvaluation:
    case: str
    captures: int = 0                        # fisheye frames in the input bag
    floor: object | None = None              # scoring.floor.FloorScore of the case
    floor_frames: dict[int, object] = field(default_factory=dict)
    area_ratio: float = math.nan             # mean A2 / mean A1
    a1_m2: float = math.nan
    a2_m2: float = math.nan
    a2_truth_m2: float = math.nan            # mean true visible floor area (truth mask on the true plane)
    a2_share: float = math.nan               # A2 over the true A2, summed over the truth frames (none: 0)
    sector_share: float = math.nan           # bins equal to the truth's, over every true sector
    sector_matches: int = 0                  # sectors whose bin equals the truth's
    sector_total: int = 0                    # 5 per true frame (an unanswered frame: 5 misses)
    sector_score: object | None = None       # scoring.sectors.SectorScore over the paired frames
    grid_iou: float = math.nan               # mean IoU of /free_space/grid's free cells with the true walkable floor
    doors: object | None = None              # scoring.doors result
    false_doors: int | None = None
    doors_detected: int = 0                  # door poses over all frames
    commands: list[str] = field(default_factory=list)
    missing_answers: list[int] = field(default_factory=list)   # true stamps without /guidance/sectors
    notes: dict[str, str] = field(default_factory=dict)        # score -> why it is n/a


def read_messages(bag: Path, wanted: tuple[str, ...]) -> dict[str, list]:
    """{topic: [deserialised rosbags message, ...]} in bag order for the wanted topics present."""
    from rosbags.highlevel import AnyReader
    out: dict[str, list] = {t: [] for t in wanted}
    with AnyReader([Path(bag)]) as reader:
        conns = [c for c in reader.connections if c.topic in wanted]
        if not conns:    # rosbags reads every topic when given no connection
            return out
        for conn, _t, raw in reader.messages(connections=conns):
            out[conn.topic].append(reader.deserialize(raw, conn.msgtype))
    return out


def by_stamp(messages: list) -> dict[int, object]:
    from msg_adapters import stamp_to_ns
    return {stamp_to_ns(m.header.stamp): m for m in messages}


def _module(name: str):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


EVALUATED_TOPICS = (topics.FLOOR_EXPANDED_MASK, topics.FLOOR_DEPTH_MASK, topics.FLOOR_PLANE,
                    topics.GUIDANCE_SECTORS, topics.GUIDANCE_COMMAND, topics.DOOR_POSES, topics.FREE_SPACE_GRID)
TRUTH_FLOOR_PLANE = '/ground_truth/floor_plane'   # the simulator's extra truth (depth stamps)


def evaluate_case(input_bag: Path, output_bag: Path, *, rig_file: Path | None = None,
                  recorded: dict[str, list] | None = None) -> CaseEvaluation:
    """Every score that can be computed for one case; the rest explained in notes.

    recorded: the output bag's messages if already read (read_messages with EVALUATED_TOPICS at least).
    """
    from guidance_nodes.launcher.bag_source import BagSource
    from guidance_nodes.rig import load_rig
    input_bag, output_bag = Path(input_bag), Path(output_bag)
    ev = CaseEvaluation(case=input_bag.name)
    ev.captures = BagSource(input_bag).fisheye_count
    truth = read_messages(input_bag, topics.TRUTH_TOPICS + (TRUTH_FLOOR_PLANE,))
    out = recorded if recorded is not None else read_messages(output_bag, EVALUATED_TOPICS)
    ev.commands = [m.data for m in out[topics.GUIDANCE_COMMAND]]
    rig = load_rig(rig_file or (output_bag / 'rig.yaml' if (output_bag / 'rig.yaml').is_file()
                                else input_bag / 'rig.yaml'))
    _floor(ev, truth, out, rig)
    _sectors(ev, truth, out)
    _grid_iou(ev, truth, out, rig)
    _doors(ev, truth, out)
    return ev


def _grid_iou(ev: CaseEvaluation, truth: dict, out: dict, rig) -> None:
    """Mean over frames of the IoU of the grid's free cells with the truth's walkable cells."""
    from guidance_nodes.geometry.camera_models import fisheye_model
    from guidance_nodes.free_space import GridSpec
    from guidance_nodes.scoring.sectors import free_iou, true_free_cells
    from msg_adapters import image_to_array, occupancy_to_grid
    from guidance_nodes.plane_message import transform_to_floor_plane
    grids = by_stamp(out.get(topics.FREE_SPACE_GRID, []))
    masks = by_stamp(truth.get(topics.TRUTH_FLOOR_MASK, []))
    planes = by_stamp(truth.get(TRUTH_FLOOR_PLANE, []))
    if not (grids and masks and planes):
        ev.notes['grid IoU'] = 'needs /free_space/grid and the truth floor mask and plane'
        return
    model, spec, ious = fisheye_model(rig.fisheye), GridSpec(), []
    for stamp, grid in grids.items():
        depth_stamp = nearest_stamp(sorted(planes), stamp, PAIR_TOLERANCE_NS)
        if stamp not in masks or depth_stamp is None:
            continue
        truth_cells = true_free_cells(image_to_array(masks[stamp]),   # mono8, 255 = floor
                                      transform_to_floor_plane(planes[depth_stamp]),
                                      rig.T_fisheye_depth, model, spec)
        cells, resolution_m, origin_xy = occupancy_to_grid(grid)
        ious.append(free_iou(cells, resolution_m, origin_xy, truth_cells, spec.resolution_m, spec.origin_xy))
    ious = [v for v in ious if not math.isnan(v)]
    ev.grid_iou = float(np.mean(ious)) if ious else math.nan


def _floor(ev: CaseEvaluation, truth: dict, out: dict, rig) -> None:
    from msg_adapters import image_to_array
    floor = _module('guidance_nodes.scoring.floor')
    expanded = {s: image_to_array(m) > 127 for s, m in by_stamp(out[topics.FLOOR_EXPANDED_MASK]).items()}
    try:
        areas = _areas(out, expanded, rig)
        ev.a1_m2, ev.a2_m2 = _mean_areas(areas)
        ev.area_ratio = ev.a2_m2 / ev.a1_m2 if ev.a1_m2 > 0 else math.nan
        _truth_areas(ev, truth, areas, rig)
    except ImportError as err:
        ev.notes['AR'] = f'area functions missing ({err})'
    if floor is None:
        ev.notes['floor'] = 'guidance_nodes.scoring.floor does not exist yet'
        return
    truth_masks = {s: floor.as_mask(image_to_array(m)) for s, m in by_stamp(truth[topics.TRUTH_FLOOR_MASK]).items()}
    if not truth_masks:
        ev.notes['floor'] = 'no /ground_truth/fisheye_floor_mask in the bag'
        return
    result = floor.score_bag(None, expanded, truth=truth_masks)
    ev.floor, ev.floor_frames = result.case, result.frames
    if result.missing:
        ev.notes['floor'] = f'{len(result.missing)} truth frames had no expanded mask (scored as R = 0)'


def _areas(out: dict, expanded: dict[int, np.ndarray], rig) -> dict[int, tuple[float, float]]:
    """{fisheye stamp: (A1 depth floor, A2 expanded floor) in m^2} over the frames with a plane."""
    from guidance_nodes.geometry.camera_models import depth_model
    from guidance_nodes.geometry.floor_frame import plane_from_footprint
    from guidance_nodes.geometry.plane_area import pinhole_floor_area_m2
    from msg_adapters import image_to_array, transform_to_matrix
    planes = {s: plane_from_footprint(transform_to_matrix(m)) for s, m in by_stamp(out[topics.FLOOR_PLANE]).items()}
    depth_masks = by_stamp(out[topics.FLOOR_DEPTH_MASK])
    dmodel = depth_model(rig.depth)
    areas = {}
    for stamp, mask in expanded.items():
        depth_stamp = nearest_stamp(sorted(planes), stamp, PAIR_TOLERANCE_NS)   # unpaired rigs: nearest
        if depth_stamp is None or depth_stamp not in depth_masks:
            continue
        plane = planes[depth_stamp]
        a1 = pinhole_floor_area_m2(image_to_array(depth_masks[depth_stamp]) > 127, dmodel, plane,
                                   max_range_m=MAX_AREA_DISTANCE_M)
        areas[stamp] = (a1, fisheye_floor_area_m2(mask, plane, rig))
    return areas


def fisheye_floor_area_m2(mask: np.ndarray, plane, rig) -> float:
    """The floor area (m^2, up to MAX_AREA_DISTANCE_M) a full-size fisheye mask covers on a depth-frame plane."""
    from guidance_nodes.floor_expansion.working_grid import ray_plane_cosines, working_grid
    from guidance_nodes.geometry.camera_models import fisheye_model
    from guidance_nodes.geometry.plane_area import area_on_plane_m2
    grid = working_grid(fisheye_model(rig.fisheye), AREA_SCALE)
    h, w = grid.shape
    small = cv2.resize(mask.view(np.uint8) * np.uint8(255), (w, h), interpolation=cv2.INTER_AREA) > 127
    plane_fisheye = plane.transformed(rig.T_fisheye_depth)
    return area_on_plane_m2(ray_plane_cosines(grid, plane_fisheye)[small], grid.omega[small],
                            plane_fisheye.offset, max_range_m=MAX_AREA_DISTANCE_M)


def _mean_areas(areas: dict[int, tuple[float, float]]) -> tuple[float, float]:
    """Mean A1 and mean A2 over the frames with a plane (NaN, NaN without any)."""
    if not areas:
        return math.nan, math.nan
    a1, a2 = zip(*areas.values())
    return float(np.mean(a1)), float(np.mean(a2))


def _truth_areas(ev: CaseEvaluation, truth: dict, areas: dict[int, tuple[float, float]], rig) -> None:
    """The true visible floor area (the truth mask on the true plane) and A2's share of it over the
    truth frames (a frame without a plane or mask has A2 = 0)."""
    from guidance_nodes.plane_message import transform_to_floor_plane
    from msg_adapters import image_to_array
    masks = by_stamp(truth.get(topics.TRUTH_FLOOR_MASK, []))
    planes = by_stamp(truth.get(TRUTH_FLOOR_PLANE, []))
    true_a2, got_a2 = [], []
    for stamp, message in masks.items():
        depth_stamp = nearest_stamp(sorted(planes), stamp, PAIR_TOLERANCE_NS)
        if depth_stamp is None:
            continue
        true_a2.append(fisheye_floor_area_m2(image_to_array(message) > 127,
                                             transform_to_floor_plane(planes[depth_stamp]), rig))
        got_a2.append(areas.get(stamp, (0.0, 0.0))[1])
    if not true_a2:
        ev.notes['true A2'] = 'needs the truth floor mask and plane'
        return
    ev.a2_truth_m2 = float(np.mean(true_a2))
    ev.a2_share = float(np.sum(got_a2) / np.sum(true_a2)) if np.sum(true_a2) > 0 else math.nan


def nearest_stamp(stamps: list[int], stamp: int, tolerance_ns: int) -> int | None:
    """The sorted stamp nearest to `stamp` within tolerance, else None."""
    if not stamps:
        return None
    i = int(np.searchsorted(stamps, stamp))
    best = min((stamps[j] for j in (i - 1, i) if 0 <= j < len(stamps)), key=lambda s: abs(s - stamp))
    return best if abs(best - stamp) <= tolerance_ns else None


def _sectors(ev: CaseEvaluation, truth: dict, out: dict) -> None:
    scoring = _module('guidance_nodes.scoring.sectors')
    true = {s: np.asarray(m.ranges, float) for s, m in by_stamp(truth[topics.TRUTH_SECTORS]).items()}
    got = {s: np.asarray(m.ranges, float) for s, m in by_stamp(out[topics.GUIDANCE_SECTORS]).items()}
    if not true:
        ev.notes['sectors'] = 'no /ground_truth/sectors in the bag'
        return
    if scoring is None:
        ev.notes['sectors'] = 'guidance_nodes.scoring.sectors does not exist yet'
        return
    paired = sorted(set(true) & set(got))
    ev.missing_answers = sorted(set(true) - set(got))
    if paired:
        ev.sector_score = scoring.sector_bin_agreement(np.array([got[s] for s in paired]),
                                                       np.array([true[s] for s in paired]))
        ev.sector_matches = ev.sector_score.matches
    ev.sector_total = 5 * len(true)
    ev.sector_share = ev.sector_matches / ev.sector_total


def _doors(ev: CaseEvaluation, truth: dict, out: dict) -> None:
    """Detections on /doors/poses against /ground_truth/doors, frame by frame (by stamp).

    Only verified detections are outputs, so they stand for the hypotheses too: Hd is then the
    share of doors in view that were found, and Dd is 1 by construction (not reported).
    """
    from msg_adapters import pose_array_to_matrices
    detections = {s: list(pose_array_to_matrices(m)) for s, m in by_stamp(out[topics.DOOR_POSES]).items()}
    ev.doors_detected = sum(len(d) for d in detections.values())
    scoring = _module('guidance_nodes.scoring.doors')
    if scoring is None:
        ev.notes['doors'] = 'guidance_nodes.scoring.doors does not exist yet'
        return
    if not truth[topics.TRUTH_DOORS]:
        ev.notes['doors'] = 'no /ground_truth/doors in the bag'
        return
    true_doors = {s: scoring.marker_poses(m) for s, m in _marker_stamps(truth[topics.TRUTH_DOORS]).items()}
    frames = [scoring.score_frame(true_doors.get(s, []), detections.get(s, []), detections.get(s, []))
              for s in sorted(set(true_doors) | set(detections))]
    ev.doors = scoring.total(frames)
    ev.false_doors = ev.doors.false_doors


def _marker_stamps(messages: list) -> dict[int, object]:
    """MarkerArrays by the stamp of their markers (an empty array has none: left out)."""
    from msg_adapters import stamp_to_ns
    out = {}
    for msg in messages:
        stamps = {stamp_to_ns(m.header.stamp) for m in msg.markers}
        if len(stamps) == 1:
            out[stamps.pop()] = msg
    return out
