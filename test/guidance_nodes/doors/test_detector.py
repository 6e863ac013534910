# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
DoorDetector on synthetic fisheye renders, the bundled door bags and the real OCam corridor.

The synthetic renders come from door_scenes.py. The vertical views drawn go to the session's
`pictures` folder.
"""
from __future__ import annotations

from dataclasses import replace
import math
from pathlib import Path

import cv2
from door_scenes import chest_plane
from door_scenes import distractors_scene
from door_scenes import DOOR
from door_scenes import doors_scene
from door_scenes import framed_door
from door_scenes import PLANE
from door_scenes import Rect
from door_scenes import render
from door_scenes import RIG
from door_scenes import save_picture
from door_scenes import Scene
from door_scenes import turned
from guidance_nodes import paths
from guidance_nodes.doors.detector import DoorDetector
from guidance_nodes.doors.detector import ONE_LINE
from guidance_nodes.doors.options import DoorOptions
from guidance_nodes.doors.vertical_view import build_view
from guidance_nodes.doors.vertical_view import view_transform
from guidance_nodes.doors.vertical_view import ViewSpec
from guidance_nodes.failure import Reason
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.geometry.floor_frame import FloorPlane
from guidance_nodes.options import with_values
from guidance_nodes.rig import rig_from_dict
import numpy as np
import pytest


# ------------------------------------------------------------------ detection

def _yaw_error_deg(a: float, b: float) -> float:
    d = math.degrees(a - b) % 360
    return min(d, 360 - d)


def test_closed_and_open_doors_are_found_where_they_are(doors_render, pictures):
    img, mask, truth = doors_render
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    save_picture(pictures, 'doors', result)
    assert result.reason == ''
    assert len(result.doors) == 2, [(d.centre_xyz, d.kind) for d in result.doors]
    for (xy, yaw) in truth:
        near = [d for d in result.doors if math.dist(d.centre_xyz[:2], xy) < 0.15]
        assert len(near) == 1, f'no door at {xy}: {[d.centre_xyz for d in result.doors]}'
        door = near[0]
        assert _yaw_error_deg(door.yaw_rad, yaw) < 5
        assert door.width_m == pytest.approx(0.9, abs=0.15)
        assert door.height_m == pytest.approx(2.05, abs=0.08)
        assert door.centre_xyz[2] == 0.0
    kinds = {round(d.centre_xyz[0]): d.kind for d in result.doors}
    assert kinds == {3: 'panel', 1: 'dark'}


def test_window_with_a_sill_is_not_a_door(doors_render):
    img, mask, _ = doors_render
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    assert not [d for d in result.doors if d.centre_xyz[1] < -0.3]


def test_distractors_give_no_door(pictures):
    img, mask = render(distractors_scene(), RIG, PLANE, seed=1)
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    save_picture(pictures, 'distractors', result)
    assert result.doors == [], [(d.centre_xyz, d.width_m, d.height_m) for d in result.doors]
    # the wardrobe's front edges are lines on the floor boundary, and the wall check refused them
    # (on the wardrobe's front or on the wall behind it)
    wardrobe = [h for h in result.hypotheses if 0.2 < h.centre_xy[1] < 1.2
                and h.centre_xy[0] < 3.1]
    assert wardrobe and not any(h.on_wall for h in wardrobe)


def test_door_seen_from_an_angle_and_a_tilted_rig(pictures):
    """The room turned 35 deg (the door off to the right) and the rig rolled 4 deg."""
    scene, truth = doors_scene()
    yaw = math.radians(-35)
    roll = math.radians(4)
    Rz = np.array([[math.cos(roll), -math.sin(roll), 0], [math.sin(roll), math.cos(roll), 0],
                   [0, 0, 1]])
    plane = FloorPlane(normal=Rz @ PLANE.normal, offset=1.3)   # rolled about the optical axis
    img, mask = render(turned(scene, yaw), RIG, plane, seed=2)
    result = DoorDetector().detect(img, mask, plane, RIG)
    save_picture(pictures, 'turned', result)
    c, s = math.cos(yaw), math.sin(yaw)
    expected = [((c * x - s * y, s * x + c * y), door_yaw + yaw) for (x, y), door_yaw in truth]
    centres = [d.centre_xyz[:2] for d in result.doors]
    front = [d for d in result.doors if math.dist(d.centre_xyz[:2], expected[0][0]) < 0.2]
    assert front and _yaw_error_deg(front[0].yaw_rad, expected[0][1]) < 6, centres
    assert all(min(math.dist(c, e) for e, _ in expected) < 0.3 for c in centres), centres


def test_wall_between_two_doors_is_not_a_door(pictures):
    """
    A two-tone wall (its colour changes at 2.05 m) between two doors 0.9 m apart.

    The stretch between them has 'jambs', a colour of its own and a 'top edge' at a door's height.
    """
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)),
                     ((3.0, -2.5), (-1.0, -2.5))])
    # upper band of the wall
    s.rects.append(Rect((3.0, 5.0), (3.0, -5.0), 2.05, 2.6, (150, 170, 110)))
    s.rects.append(Rect((3.0, 1.5), (3.0, 0.6), 0.0, 2.05, DOOR))
    s.rects.append(Rect((3.0, -0.3), (3.0, -1.2), 0.0, 2.05, (40, 40, 150)))
    img, mask = render(s, RIG, PLANE, seed=3)
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    save_picture(pictures, 'between_doors', result)
    assert not [d for d in result.doors if abs(d.centre_xyz[1] - 0.15) < 0.3], \
        [(d.centre_xyz, d.width_m) for d in result.doors]


@pytest.mark.parametrize('change', ['eroded', 'dilated'])
def test_an_imprecise_floor_mask_moves_no_door(doors_render, change, pictures):
    """
    The floor mask 10 px short of the walls or 10 px up them.

    The doors found (if any) are still where they are, never displaced (the wall line must meet the
    floor-wall junction).
    """
    img, mask, truth = doors_render
    kernel = np.ones((11, 11), np.uint8)       # 5 px at 640x480 = 10 px at the rig's 1280x960
    changed = cv2.erode(mask, kernel) if change == 'eroded' else cv2.dilate(mask, kernel)
    result = DoorDetector().detect(img, changed, PLANE, RIG)
    save_picture(pictures, f'mask_{change}', result)
    for d in result.doors:
        assert min(math.dist(d.centre_xyz[:2], xy) for xy, _ in truth) < 0.3, d


def _floor_short_of_the_walls(mask: np.ndarray, short_m: float) -> np.ndarray:
    """
    Return the mask without the floor within short_m of the front wall and the left wall.

    The front wall is at x = 3, the left wall at y = 2.5.
    """
    model = fisheye_model(RIG.fisheye)
    rays, _valid = model.pixel_rays()
    T = view_transform(PLANE, RIG.T_fisheye_depth)
    d = rays.reshape(-1, 3) @ T[:3, :3].T
    with np.errstate(divide='ignore', invalid='ignore'):
        t = -T[2, 3] / d[:, 2]
    x, y = T[0, 3] + t * d[:, 0], T[1, 3] + t * d[:, 1]
    near_wall = ((x > 3.0 - short_m) | (y > 2.5 - short_m)).reshape(mask.shape)
    return np.where(near_wall, 0, mask).astype(np.uint8)


@pytest.mark.parametrize('short_m', [0.4, 1.2])
def test_doors_are_found_when_the_floor_before_them_is_only_partly_expanded(
    doors_render, short_m, pictures
):
    """
    The expanded floor stops 0.4 m or 1.2 m short of the walls.

    The wall's foot comes from the image (the floor's colour up to the junction), and both doors
    are found where they are; with the boundary of the mask alone (wall_foot off) neither is.
    """
    img, mask, truth = doors_render
    short = _floor_short_of_the_walls(mask, short_m)
    result = DoorDetector().detect(img, short, PLANE, RIG)
    save_picture(pictures, f'floor_short_{short_m}', result)
    assert len(result.doors) == 2, [d.centre_xyz for d in result.doors]
    for xy, yaw in truth:
        assert any(math.dist(d.centre_xyz[:2], xy) < 0.15 and _yaw_error_deg(d.yaw_rad, yaw) < 5
                   for d in result.doors), (xy, [d.centre_xyz for d in result.doors])
    mask_only = with_values(DoorOptions(), {'wall_foot.enabled': False,
                                            'wall_foot.fit_walls': False})
    assert DoorDetector(options=mask_only).detect(img, short, PLANE, RIG).doors == []


def test_a_door_against_a_corner_with_its_other_jamb_hidden_is_found_by_one_line(pictures):
    """
    A door in a corner with its other jamb hidden is found by the One-line hypothesis.

    A door in the front wall with its left jamb 10 cm from the room's corner and its right jamb
    behind a person-sized box: no pair of jambs, but the One-line hypothesis at the corner is a
    door.
    """
    s = Scene(walls=[((3.0, 1.0), (3.0, -5.0)), ((-1.0, 1.0), (3.0, 1.0)),
                     ((3.0, -2.5), (-1.0, -2.5))])
    framed_door(s, (3.0, 0.9), (3.0, 0.0))
    s.boxes.append(([(2.4, -0.25), (2.7, -0.25), (2.7, 0.05), (2.4, 0.05)], 1.8, (40, 40, 160)))
    img, mask = render(s, RIG, PLANE, seed=4)
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    save_picture(pictures, 'corner_one_line', result)
    [door] = result.doors
    assert door.hypothesis == ONE_LINE and math.dist(door.centre_xyz[:2], (3.06, 0.45)) < 0.1
    assert _yaw_error_deg(door.yaw_rad, 0.0) < 5 and door.height_m == pytest.approx(2.05, abs=0.1)
    assert any(h.corner for h in result.one_line_checked)
    no_one_line = with_values(DoorOptions(), {'one_line.enabled': False})
    assert DoorDetector(options=no_one_line).detect(img, mask, PLANE, RIG).doors == []


def test_a_leaky_floor_mask_gives_no_door(doors_render):
    """Floor that climbs the walls (as a poor expansion does) leaves no wall line: no door."""
    img, mask, _ = doors_render
    model = fisheye_model(RIG.fisheye)
    rays, valid = model.pixel_rays()
    T = view_transform(PLANE, RIG.T_fisheye_depth)
    below_horizon = ((rays.reshape(-1, 3) @ T[:3, :3].T)[:, 2] < -0.02).reshape(mask.shape) & valid
    leaky = np.where(below_horizon, 255, 0).astype(np.uint8)
    assert DoorDetector().detect(img, leaky, PLANE, RIG).doors == []


def test_bad_inputs_give_a_reason_not_an_exception(doors_render):
    img, mask, _ = doors_render
    det = DoorDetector()
    img_before, mask_before = img.copy(), mask.copy()
    assert 'no floor plane' in det.detect(img, mask, None, RIG).reason
    assert 'shape' in det.detect(img[:100], mask, PLANE, RIG).reason
    assert 'shape' in det.detect(img, mask[:, :10], PLANE, RIG).reason
    assert 'no floor' in det.detect(img, np.zeros_like(mask), PLANE, RIG).reason
    nan_plane = FloorPlane(normal=np.array([np.nan, 0, 1.0]), offset=1.3)
    assert det.detect(img, mask, nan_plane, RIG).reason
    below = FloorPlane(normal=PLANE.normal, offset=0.0)
    assert det.detect(img, mask, below, RIG).doors == []
    grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    assert det.detect(grey, mask, PLANE, RIG).reason == ''     # mono8 is accepted
    # inputs untouched
    assert np.array_equal(img, img_before) and np.array_equal(mask, mask_before)


def test_failures_carry_a_code_and_only_misfit_inputs_are_bad_input(doors_render):
    """
    The node reports bad_input as rejected input.

    A missing or broken plane and images of the wrong size are; a mask without floor, a camera
    below the plane and no boundary in view are not.
    """
    img, mask, _ = doors_render
    img_before, mask_before = img.copy(), mask.copy()
    det = DoorDetector()
    cases = [(det.detect(img, mask, None, RIG), Reason.NO_PLANE, True),
             (det.detect(img, mask, FloorPlane(normal=np.array([np.nan, 0, 1.0]), offset=1.3),
                         RIG),
              Reason.BAD_PLANE, True),
             (det.detect(img[:100], mask, PLANE, RIG), Reason.BAD_IMAGE, True),
             (det.detect(img, mask[:, :10], PLANE, RIG), Reason.BAD_FLOOR_MASK, True),
             (det.detect(img.astype(np.uint16), mask, PLANE, RIG), Reason.BAD_IMAGE, True),
             (det.detect(img, np.zeros_like(mask), PLANE, RIG), Reason.NO_FLOOR, False),
             (det.detect(img, mask, FloorPlane(normal=PLANE.normal, offset=0.0), RIG),
              Reason.CAMERA_HEIGHT, False)]
    for result, code, bad in cases:
        assert (
            result.failure.code is code and result.bad_input is bad and result.doors == []
        ), result.failure
    top = np.zeros_like(mask)
    # floor only above the horizon: no boundary below it
    top[:40] = 255
    result = det.detect(img, top, PLANE, RIG)
    assert result.failure.code is Reason.NO_FLOOR_BOUNDARY and not result.bad_input
    assert det.detect(img, mask, PLANE, RIG).failure is None
    np.testing.assert_array_equal(img, img_before)              # inputs untouched
    np.testing.assert_array_equal(mask, mask_before)


def test_the_view_is_reused_while_the_plane_holds_still(doors_render):
    img, mask, _ = doors_render
    det = DoorDetector()
    det.detect(img, mask, PLANE, RIG)
    det.detect(img, mask, PLANE, RIG)
    assert det.cache.builds == 1
    det.detect(img, mask, chest_plane(pitch_deg=47.0), RIG)
    assert det.cache.builds == 2


def test_the_view_keeps_its_tables_when_only_the_height_changes(doors_render):
    img, mask, _ = doors_render
    det = DoorDetector()
    first = det.detect(img, mask, PLANE, RIG)
    lower = det.detect(img, mask, chest_plane(height_m=1.25), RIG)
    assert det.cache.builds == 1
    assert lower.view.map_u is first.view.map_u                   # the same tables ...
    # ... for the fisheye's height in the scene: 6 cm below the depth camera along its optical y
    # (make_rig's t), which is pitched 45 deg down.
    drop_m = 0.06 * math.cos(math.radians(45))
    assert first.view.camera_height_m == pytest.approx(1.3 - drop_m, abs=1e-6)
    assert lower.view.camera_height_m == pytest.approx(1.25 - drop_m, abs=1e-6)


def test_a_half_size_image_finds_the_same_doors(doors_render):
    """The node decodes JPEGs at half size: the doors (and their heights) stay where they are."""
    img, mask, truth = doors_render
    half = cv2.resize(img, (img.shape[1] // 2, img.shape[0] // 2), interpolation=cv2.INTER_AREA)
    full = DoorDetector().detect(img, mask, PLANE, RIG)
    reduced = DoorDetector().detect(half, mask, PLANE, RIG)
    assert reduced.reason == '' and len(reduced.doors) == len(full.doors) == len(truth)
    for door in reduced.doors:
        twin = min(full.doors, key=lambda d: math.dist(d.centre_xyz, door.centre_xyz))
        assert math.dist(twin.centre_xyz, door.centre_xyz) < 0.05 and twin.kind == door.kind
        assert door.height_m == pytest.approx(twin.height_m, abs=0.06)
    odd = cv2.resize(img, (img.shape[1] // 2 + 1, img.shape[0] // 2), interpolation=cv2.INTER_AREA)
    bad = DoorDetector().detect(odd, mask, PLANE, RIG)
    assert bad.bad_input and bad.doors == [] and 'reduced' in bad.reason


def test_options_from_node_parameters_change_the_result(doors_render):
    img, mask, _ = doors_render
    # the node's parameters are the options' paths (declare_options)
    narrow = with_values(DoorOptions(), {'hypotheses.width_max_m': 0.7, 'door_thickness_m': 0.05})
    # 0.9 m doors are too wide
    assert DoorDetector(options=narrow).detect(img, mask, PLANE, RIG).doors == []
    result = DoorDetector(options=replace(narrow, hypotheses=replace(narrow.hypotheses,
                                                                     width_max_m=1.4))).detect(
        img, mask, PLANE, RIG)
    assert result.doors and all(d.thickness_m == 0.05 for d in result.doors)


# ------------------------------------------------------------------ bundled bags, real corridor

def _door_bags() -> list[Path]:
    return sorted(p for p in paths.bags_dir().glob('door*') if (p / 'metadata.yaml').is_file())


def test_bundled_door_bags_have_no_false_door():
    """With the bags' true floor and plane: no false door in any frame, and doors are found."""
    import sys
    sys.path.insert(0, str(paths.source_root() / 'benchmarks'))
    from bench_doors import bench_bag   # the benchmark's own reading and scoring
    # Measured 2026-12-21 on doors12 (issue 12: wall_foot, One-line; both kinds pooled over
    # door1..door10: Hd 67.6 % = 209 / 309, Dd 52.2 % = 109 / 209): doors found (verified) per bag,
    # of those in view.
    measured = {'door1_corridor_natural': (14, 30), 'door2_office_natural': (19, 20),
                'door3_hall_artificial': (15, 39),
                'door4_dim_artificial': (12, 39), 'door5_bright_artificial': (5, 30),
                'door6_double_lobby': (0, 30),
                'door7_people_chairs': (4, 28), 'door8_architraves': (10, 30),
                'door9_corners': (16, 28),
                'door10_near_far': (14, 35)}
    assert [b.name for b in _door_bags()] == sorted(measured)
    in_view = in_hypotheses = verified = 0
    for bag in _door_bags():
        score, *_timing = bench_bag(bag, floor='truth', floor_cache=None, repeat=1, pictures=None,
                                    profiler=None)
        assert (
            score.false_doors == 0
        ), f'{bag.name}: {score.false_doors} false doors in {score.frames} frames'
        found, seen = measured[bag.name]
        assert score.in_view == seen and score.verified >= found, (bag.name, score)
        in_view, in_hypotheses, verified = (
            in_view + score.in_view, in_hypotheses + score.in_hypotheses,
            verified + score.verified,)
    assert (
        in_hypotheses / in_view >= 0.676 - 0.005 and verified / in_hypotheses >= 0.522 - 0.005
    ), (in_view, in_hypotheses, verified)


CORRIDOR = paths.real_data('ocam_corridor_komatsu')


@pytest.mark.skipif(not (CORRIDOR / 'img0.jpg').is_file(), reason=f'{CORRIDOR} is absent')
def test_real_corridor_jambs_are_vertical_lines(pictures):
    """
    The real 185 deg OCam corridor: in the vertical view the door jambs are strong columns.

    Plane assumed: camera 0.85 m above the floor, pitched 4 deg down and rolled -0.5 deg (found
    by making the jambs vertical). With a floor mask that floods every ray below the horizon
    (no wall line at all) nothing may be verified.
    """
    rig = rig_from_dict({'depth': {'width': 640, 'height': 480, 'fx': 570.3, 'fy': 570.3,
                                   'cx': 319.5, 'cy': 239.5},
                         'fisheye': {'width': 1600, 'height': 1600, 'fov_deg': 185,
                                     'model': 'ocam', 'ocam_file': 'calib_results_0.txt'},
                         'extrinsics': {'R': np.eye(3).tolist(), 't': [0.0, 0.0, 0.0]}},
                        base_dir=CORRIDOR)
    p, r = math.radians(4.0), math.radians(-0.5)
    Rz = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
    plane = FloorPlane(normal=Rz @ np.array([0.0, -math.cos(p), -math.sin(p)]), offset=0.85)
    img = cv2.imread(str(CORRIDOR / 'img0.jpg'))
    model = fisheye_model(rig.fisheye)
    T = view_transform(plane, rig.T_fisheye_depth)
    view = build_view(model, T, spec=ViewSpec())
    grey = cv2.cvtColor(view.sample(img), cv2.COLOR_BGR2GRAY)
    gx = np.abs(cv2.Sobel(grey, cv2.CV_32F, 1, 0))
    band = gx[100:260]                     # the doors' height in the view
    strength = band.mean(axis=0)
    # the jambs of the green door (cols ~312 and ~398) stand out of the wall around them
    for col in (312, 398):
        assert strength[col - 3:col + 4].max() > 4 * np.median(strength[col - 40:col + 40])
    rays, valid = model.pixel_rays()
    flood = (((rays.reshape(-1, 3) @ T[:3, :3].T)[:, 2] < -0.02).reshape(valid.shape) & valid)
    result = DoorDetector().detect(img, np.where(flood, 255, 0).astype(np.uint8), plane, rig)
    save_picture(pictures, 'corridor_flooded', result)
    assert result.doors == []


# The corridor's doors in the vertical view of the plane below (columns of their jambs, looked at):
# the brown door on the left, the green door at the back of the alcove, the grey door with the
# vent, the tall brown door on the right.
CORRIDOR_DOORS_COLS = {'brown left': (153, 240), 'green (alcove)': (341, 400),
                       'grey, vent': (453, 525),
                       'brown right': (537, 582)}
# the camera above the floor (the green door is 2.05 m tall by the cross ratio)
CORRIDOR_HEIGHT_M = 0.77


def _corridor_rig_and_plane():
    """
    Return the rig of the OCam fisheye and the floor plane of the real corridor.

    The rig has a virtual depth camera pitched 50 deg down (the seed's source, as in
    test_expander); the floor is 0.77 m below the lens, the camera pitched 4 deg down, rolled -0.5
    deg.
    """
    from guidance_nodes.geometry.floor_frame import invert_transform
    from guidance_nodes.rig import DepthIntrinsics, FisheyeIntrinsics, Rig
    depth = DepthIntrinsics('camera_depth_optical_frame', 640, 480, 570.3, 570.3, 319.5, 239.5,
                            0.001, 0.5, 4.0)
    fisheye = FisheyeIntrinsics('fisheye_optical_frame', 1600, 1600, 185.0, 'ocam',
                                ocam_file=CORRIDOR / 'calib_results_0.txt')
    a = math.radians(50.0)
    R = np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])
    rig = Rig(depth=depth, fisheye=fisheye, R=R, t=np.zeros(3))
    p, r = math.radians(4.0), math.radians(-0.5)
    Rz = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
    plane_fisheye = FloorPlane(normal=Rz @ np.array([0.0, -math.cos(p), -math.sin(p)]),
                               offset=CORRIDOR_HEIGHT_M)
    return rig, plane_fisheye.transformed(invert_transform(rig.T_fisheye_depth))


@pytest.mark.skipif(not (CORRIDOR / 'img0.jpg').is_file(), reason=f'{CORRIDOR} is absent')
def test_real_corridor_with_its_expanded_floor_has_no_false_door(pictures):
    """
    The real corridor's expanded floor gives the door detector no false door.

    The real corridor through the floor stage (plane and a virtual depth seed, as a mount would
    give) and the door detector: the jambs of the four near doors are vertical lines, and every
    door it reports is one of them (none is: see DESIGN.md's door section for where it fails).
    """
    from guidance_nodes.floor_expansion.expander import FloorExpander
    rig, plane = _corridor_rig_and_plane()
    img = cv2.imread(str(CORRIDOR / 'img0.jpg'))
    floor = FloorExpander(rig).expand(img, plane, np.ones((480, 640), bool))
    assert not floor.reason
    result = DoorDetector().detect(img, floor.mask.view(np.uint8) * np.uint8(255), plane, rig)
    save_picture(pictures, 'corridor_komatsu', result)
    assert result.failure is None
    cols = [line.col for line in result.lines]
    jambs = [c for span in CORRIDOR_DOORS_COLS.values() for c in span]
    near = [j for j in jambs if min(abs(c - j) for c in cols) <= 4]
    assert len(near) >= 7, (cols, jambs)
    for door in result.doors:       # a door found must be one of the four
        col = door.columns[0] + door.columns[1]
        assert any(2 * lo - 8 <= col <= 2 * hi + 8 for lo,
                   hi in CORRIDOR_DOORS_COLS.values()), door
