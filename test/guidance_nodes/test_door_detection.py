"""Door detection on synthetic fisheye renders, the bundled door bags and the real OCam corridor.

The renders are ray-cast here from the camera models: a room of vertical rectangles (walls,
doors with frame trims, a hole into a dark room, windows, patches, pictures) and boxes
(wardrobes) on a floor. Pictures of the vertical view go to /tmp/doors/test_*.png.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import cv2
import numpy as np
import pytest

from guidance_nodes import paths
from guidance_nodes.geometry.camera_models import fisheye_model
from guidance_nodes.door_detection import (DoorDetector, DoorOptions, detect_doors, draw_view,
                                           door_options)
from guidance_nodes.door_lines import ViewSpec, build_view, floor_boundary, view_transform
from guidance_nodes.geometry.floor_frame import FloorPlane, footprint_transform, invert_transform
from guidance_nodes.rig import rig_from_dict

PICTURES = Path('/tmp/doors')
WALL = (200, 212, 222)
FLOOR = (110, 125, 140)
DOOR = (50, 85, 140)
TRIM = (235, 238, 240)
DARK = (22, 22, 26)


# ------------------------------------------------------------------ a small ray caster

@dataclass
class Rect:
    """A vertical rectangle from xy0 to xy1 between heights z0 and z1 (user_footprint)."""
    xy0: tuple
    xy1: tuple
    z0: float
    z1: float
    bgr: tuple
    hole: bool = False          # a hole in its wall: rays pass into a dark room


@dataclass
class Scene:
    walls: list = field(default_factory=list)   # (xy0, xy1), 2.6 m tall
    rects: list = field(default_factory=list)
    boxes: list = field(default_factory=list)   # (corners (4, 2) counter-clockwise, height, bgr)


def make_rig(width: int = 640, height: int = 480):
    scale = width / 1280
    return rig_from_dict({
        'depth': dict(width=640, height=480, fx=570.3, fy=570.3, cx=319.5, cy=239.5),
        'fisheye': dict(width=width, height=height, fov_deg=182, model='equidistant', fx=330.0 * scale,
                        fy=330.0 * scale, cx=(width - 1) / 2, cy=(height - 1) / 2, k=[0.0, 0.0, 0.0, 0.0]),
        'extrinsics': dict(R=np.eye(3).tolist(), t=[0.0, -0.06, 0.0])})


def chest_plane(pitch_deg: float = 45.0, height_m: float = 1.3) -> FloorPlane:
    p = math.radians(pitch_deg)
    return FloorPlane(normal=np.array([0.0, -math.cos(p), -math.sin(p)]), offset=height_m)


def _hit_rect(o, d, xy0, xy1, z0, z1):
    a, b = np.asarray(xy0, float), np.asarray(xy1, float)
    length = np.linalg.norm(b - a)
    along = (b - a) / length
    normal = np.array([-along[1], along[0]])
    denom = d[:, :2] @ normal
    with np.errstate(divide='ignore', invalid='ignore'):
        t = ((a - o[:2]) @ normal) / denom
    p = o + t[:, None] * d
    s = (p[:, :2] - a) @ along
    hit = (t > 1e-6) & (s >= 0) & (s <= length) & (p[:, 2] >= z0) & (p[:, 2] <= z1)
    return np.where(hit, t, np.inf)


def render(scene: Scene, rig, plane: FloorPlane, *, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(bgr, floor mask) of the scene; the mask is the lit floor (not the dark room's)."""
    model = fisheye_model(rig.fisheye)
    rays, valid = model.pixel_rays()
    T = invert_transform(rig.T_fisheye_depth @ footprint_transform(plane))
    d = rays.reshape(-1, 3).astype(np.float64) @ T[:3, :3].T
    o = T[:3, 3]
    with np.errstate(divide='ignore', invalid='ignore'):
        t_floor = np.where(-o[2] / d[:, 2] > 0, -o[2] / d[:, 2], np.inf)
    t_wall = np.full(len(d), np.inf)
    for xy0, xy1 in scene.walls:
        t_wall = np.minimum(t_wall, _hit_rect(o, d, xy0, xy1, 0.0, 2.6))
    t_hole = np.full(len(d), np.inf)
    for r in (r for r in scene.rects if r.hole):
        th = _hit_rect(o, d, r.xy0, r.xy1, r.z0, r.z1)
        with np.errstate(invalid='ignore'):
            through = np.isfinite(th) & (np.abs(th - t_wall) < 0.02)
        t_hole, t_wall = np.where(through, th, t_hole), np.where(through, np.inf, t_wall)
    colour = np.zeros((len(d), 3))
    best = np.full(len(d), np.inf)

    def take(t, bgr):
        nonlocal best
        closer = t < best
        best = np.where(closer, t, best)
        colour[closer] = bgr
        return closer

    floor = take(t_floor, FLOOR) & ~(t_floor > t_hole)
    colour[(t_floor > t_hole) & (best == t_floor)] = DARK
    floor &= ~take(t_wall, WALL)
    behind = np.isfinite(t_hole) & ~np.isfinite(best)
    colour[behind], best[behind] = DARK, t_hole[behind] + 3.0
    for r in (r for r in scene.rects if not r.hole):
        tr = _hit_rect(o, d, r.xy0, r.xy1, r.z0, r.z1)
        floor &= ~take(np.where(np.isfinite(tr) & (tr <= best + 0.02), tr - 0.01, np.inf), r.bgr)
    for corners, height, bgr in scene.boxes:
        c = np.asarray(corners, float)
        for i in range(4):
            shade = 0.8 if i % 2 else 1.0
            floor &= ~take(_hit_rect(o, d, c[i], c[(i + 1) % 4], 0.0, height), tuple(shade * np.array(bgr)))
    rng = np.random.default_rng(seed)
    img = (colour + rng.normal(0, 3.0, colour.shape)) * np.clip(1 - 0.03 * np.minimum(best, 20), 0.6, 1)[:, None]
    img[~valid.ravel()] = 0
    img = np.clip(img, 0, 255).astype(np.uint8).reshape(model.height, model.width, 3)
    mask = np.where(floor & valid.ravel(), 255, 0).astype(np.uint8).reshape(model.height, model.width)
    return img, mask


def framed_door(scene: Scene, xy0, xy1, *, height: float = 2.05, bgr=DOOR, trim_m: float = 0.06) -> None:
    """A closed door panel with trims around it on a wall (xy0 -> xy1 along the wall)."""
    a, b = np.asarray(xy0, float), np.asarray(xy1, float)
    along = (b - a) / np.linalg.norm(b - a)
    scene.rects.append(Rect(tuple(a - trim_m * along), tuple(a), 0.0, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(b), tuple(b + trim_m * along), 0.0, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(a), tuple(b), height, height + trim_m, TRIM))
    scene.rects.append(Rect(tuple(a), tuple(b), 0.0, height, bgr))


def doors_scene() -> tuple[Scene, list[tuple[tuple[float, float], float]]]:
    """Front wall 3 m ahead: a closed door and a window with a sill; left wall: an open door."""
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)), ((3.0, -2.5), (-1.0, -2.5))])
    framed_door(s, (3.0, 1.05), (3.0, 0.15))
    s.rects.append(Rect((3.0, -0.6), (3.0, -1.6), 0.9, 2.0, (235, 205, 170)))       # window
    s.rects.append(Rect((1.0, 2.5), (1.9, 2.5), 0.0, 2.05, DARK, hole=True))        # open door
    truth = [((3.0, 0.6), 0.0), ((1.45, 2.5), math.pi / 2)]
    return s, truth


def distractors_scene() -> Scene:
    """Door-like things that are not doors: a wardrobe, patches of door colour, a picture."""
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)), ((3.0, -2.5), (-1.0, -2.5))])
    # a door-coloured wardrobe 1.0 wide, 0.6 deep, 2.05 tall against the front wall
    s.boxes.append(([(2.4, 0.2), (3.0, 0.2), (3.0, 1.2), (2.4, 1.2)], 2.05, DOOR))
    s.rects.append(Rect((3.0, -0.3), (3.0, -1.3), 0.0, 1.2, DOOR))     # door-coloured, too low
    s.rects.append(Rect((3.0, -1.6), (3.0, -2.4), 1.2, 1.8, (60, 60, 160)))   # a picture
    s.rects.append(Rect((0.3, 2.5), (1.2, 2.5), 0.45, 1.75, DOOR))     # patch, off the floor
    s.rects.append(Rect((2.4, -2.5), (0.5, -2.5), 0.0, 2.05, DOOR))    # 1.9 m wide: wider than a door
    return s


def turned(scene: Scene, yaw_rad: float) -> Scene:
    """The scene turned about the wearer's vertical axis (as if the wearer had turned the other way)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)

    def rot(xy):
        return (c * xy[0] - s * xy[1], s * xy[0] + c * xy[1])
    return Scene(walls=[(rot(a), rot(b)) for a, b in scene.walls],
                 rects=[replace(r, xy0=rot(r.xy0), xy1=rot(r.xy1)) for r in scene.rects],
                 boxes=[([rot(p) for p in corners], h, bgr) for corners, h, bgr in scene.boxes])


RIG = make_rig()
PLANE = chest_plane()


@pytest.fixture(scope='module')
def doors_render():
    scene, truth = doors_scene()
    img, mask = render(scene, RIG, PLANE)
    return img, mask, truth


def _save(name: str, result) -> None:
    PICTURES.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(PICTURES / f'test_{name}.png'), draw_view(result))


# ------------------------------------------------------------------ geometry of the view

def test_world_vertical_lines_are_view_columns():
    """Points of a 3-D vertical line project, through the view's tables, onto one column."""
    model = fisheye_model(RIG.fisheye)
    T = view_transform(PLANE, RIG.T_fisheye_depth)
    view = build_view(model, T)
    for x, y in ((2.0, 0.5), (1.0, 1.8), (3.0, -2.0)):
        points = np.array([[x, y, z] for z in np.linspace(0.0, 2.0, 9)])
        pix = view.pixel_of_points(points)
        assert np.ptp(pix[:, 0]) < 1e-9                        # one column, exactly
        # and the fisheye pixel the table holds there is where the model projects the point
        p_fisheye = (points - T[:3, 3]) @ T[:3, :3]            # footprint -> fisheye frame
        uv, ok = model.project(p_fisheye)
        cols, rows = np.round(pix[:, 0]).astype(int), np.round(pix[:, 1]).astype(int)
        inside = ok & (rows >= 0) & (rows < view.spec.height_px) & view.valid[rows.clip(0, 479), cols]
        assert inside.sum() >= 5
        table = np.stack([view.map_u[rows[inside], cols[inside]], view.map_v[rows[inside], cols[inside]]], 1)
        # rounding to the view's pixel grid moves by at most half a view pixel (0.125 deg)
        assert np.abs(table - uv[inside]).max() < 1.5


def test_floor_boundary_gives_the_wall_distance(doors_render):
    img, mask, _ = doors_render
    T = view_transform(PLANE, RIG.T_fisheye_depth)
    view = build_view(fisheye_model(RIG.fisheye), T)
    boundary = floor_boundary(view, view.sample(mask, nearest=True))
    col = int(round(float(view.col_of_azimuth(math.atan2(-0.3 - T[1, 3], 3.0 - T[0, 3])))))
    expected = math.hypot(3.0 - T[0, 3], -0.3 - T[1, 3])
    assert boundary.distance_m[col] == pytest.approx(expected, rel=0.03)


# ------------------------------------------------------------------ detection

def _yaw_error_deg(a: float, b: float) -> float:
    d = math.degrees(a - b) % 360
    return min(d, 360 - d)


def test_closed_and_open_doors_are_found_where_they_are(doors_render):
    img, mask, truth = doors_render
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    _save('doors', result)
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


def test_distractors_give_no_door():
    img, mask = render(distractors_scene(), RIG, PLANE, seed=1)
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    _save('distractors', result)
    assert result.doors == [], [(d.centre_xyz, d.width_m, d.height_m) for d in result.doors]
    # the wardrobe's front edges are lines on the floor boundary, and the wall check refused them
    wardrobe = [h for h in result.hypotheses if 0.2 < h.centre_xy[1] < 1.2 and h.centre_xy[0] < 2.7]
    assert wardrobe and not any(h.on_wall for h in wardrobe)


def test_door_seen_from_an_angle_and_a_tilted_rig():
    """The room turned 35 deg (the door off to the right) and the rig rolled 4 deg."""
    scene, truth = doors_scene()
    yaw = math.radians(-35)
    roll = math.radians(4)
    Rz = np.array([[math.cos(roll), -math.sin(roll), 0], [math.sin(roll), math.cos(roll), 0], [0, 0, 1]])
    plane = FloorPlane(normal=Rz @ PLANE.normal, offset=1.3)   # rolled about the optical axis
    img, mask = render(turned(scene, yaw), RIG, plane, seed=2)
    result = DoorDetector().detect(img, mask, plane, RIG)
    _save('turned', result)
    c, s = math.cos(yaw), math.sin(yaw)
    expected = [((c * x - s * y, s * x + c * y), door_yaw + yaw) for (x, y), door_yaw in truth]
    centres = [d.centre_xyz[:2] for d in result.doors]
    front = [d for d in result.doors if math.dist(d.centre_xyz[:2], expected[0][0]) < 0.2]
    assert front and _yaw_error_deg(front[0].yaw_rad, expected[0][1]) < 6, centres
    assert all(min(math.dist(c, e) for e, _ in expected) < 0.3 for c in centres), centres


def test_wall_between_two_doors_is_not_a_door():
    """A two-tone wall (its colour changes at 2.05 m) between two doors 0.9 m apart: the stretch
    between them has 'jambs', a colour of its own and a 'top edge' at a door's height."""
    s = Scene(walls=[((3.0, 5.0), (3.0, -5.0)), ((-1.0, 2.5), (3.0, 2.5)), ((3.0, -2.5), (-1.0, -2.5))])
    s.rects.append(Rect((3.0, 5.0), (3.0, -5.0), 2.05, 2.6, (150, 170, 110)))     # upper band of the wall
    s.rects.append(Rect((3.0, 1.5), (3.0, 0.6), 0.0, 2.05, DOOR))
    s.rects.append(Rect((3.0, -0.3), (3.0, -1.2), 0.0, 2.05, (40, 40, 150)))
    img, mask = render(s, RIG, PLANE, seed=3)
    result = DoorDetector().detect(img, mask, PLANE, RIG)
    _save('between_doors', result)
    assert not [d for d in result.doors if abs(d.centre_xyz[1] - 0.15) < 0.3], \
        [(d.centre_xyz, d.width_m) for d in result.doors]


@pytest.mark.parametrize('change', ['eroded', 'dilated'])
def test_an_imprecise_floor_mask_moves_no_door(doors_render, change):
    """The floor mask 10 px short of the walls or 10 px up them: the doors found (if any) are
    still where they are, never displaced (the wall line must meet the floor-wall junction)."""
    img, mask, truth = doors_render
    kernel = np.ones((11, 11), np.uint8)       # 5 px at 640x480 = 10 px at the rig's 1280x960
    changed = cv2.erode(mask, kernel) if change == 'eroded' else cv2.dilate(mask, kernel)
    result = DoorDetector().detect(img, changed, PLANE, RIG)
    _save(f'mask_{change}', result)
    for d in result.doors:
        assert min(math.dist(d.centre_xyz[:2], xy) for xy, _ in truth) < 0.3, d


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
    assert not img.flags.writeable or img.sum() > 0             # inputs untouched (smoke)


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
    assert lower.view.camera_height_m == pytest.approx(first.view.camera_height_m - 0.05, abs=1e-6)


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
    narrow = door_options(width_min_m=0.6, width_max_m=0.7, max_distance_m=6.0, door_height_min_m=1.9,
                          door_height_max_m=2.25, min_wall_contrast=8.0, line_min_score=0.7,
                          gradient_min=40.0, door_thickness_m=0.05)
    assert detect_doors(img, mask, PLANE, RIG, options=narrow).doors == []   # 0.9 m doors are too wide
    result = detect_doors(img, mask, PLANE, RIG, options=replace(narrow, hypotheses=replace(
        narrow.hypotheses, width_max_m=1.4)))
    assert result.doors and all(d.thickness_m == 0.05 for d in result.doors)


# ------------------------------------------------------------------ bundled bags, real corridor

def _door_bags() -> list[Path]:
    return sorted(p for p in paths.bags_dir().glob('door*') if (p / 'metadata.yaml').is_file())


@pytest.mark.skipif(not _door_bags(), reason='no bundled door bags (bags/door*) yet')
def test_bundled_door_bags_have_no_false_door():
    """With the bags' true floor and plane: no false door in any frame, and doors are found."""
    import sys
    sys.path.insert(0, str(paths.source_root() / 'benchmarks'))
    from bench_doors import bench_bag   # the benchmark's own reading and scoring
    found = 0
    for bag in _door_bags():
        score, *_timing = bench_bag(bag, floor='truth', floor_cache=None, repeat=1, pictures=None, profiler=None)
        assert score.false_doors == 0, f'{bag.name}: {score.false_doors} false doors in {score.frames} frames'
        found += score.verified
    assert found > 0


CORRIDOR = paths.real_data('ocam_corridor_komatsu')


@pytest.mark.skipif(not (CORRIDOR / 'img0.jpg').is_file(), reason=f'{CORRIDOR} is absent')
def test_real_corridor_jambs_are_vertical_lines():
    """The real 185 deg OCam corridor: in the vertical view the door jambs are strong columns.

    Plane assumed: camera 0.85 m above the floor, pitched 4 deg down and rolled -0.5 deg (found
    by making the jambs vertical). With a floor mask that floods every ray below the horizon
    (no wall line at all) nothing may be verified.
    """
    rig = rig_from_dict({'depth': dict(width=640, height=480, fx=570.3, fy=570.3, cx=319.5, cy=239.5),
                         'fisheye': dict(width=1600, height=1600, fov_deg=185, model='ocam',
                                         ocam_file='calib_results_0.txt'),
                         'extrinsics': dict(R=np.eye(3).tolist(), t=[0.0, 0.0, 0.0])}, base_dir=CORRIDOR)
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
    _save('corridor_flooded', result)
    assert result.doors == []
