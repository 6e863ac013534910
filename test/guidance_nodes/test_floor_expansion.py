"""Stage 2 (floor expansion in the fisheye) on a rendered room and on a real 185 deg fisheye."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pytest

from guidance_nodes.geometry.camera_models import depth_model, fisheye_model
from guidance_nodes.floor_expansion import (ExpansionOptions, FloorExpander, border_band, colour_bins,
                                            enclosed_holes, label_histograms, n_colour_bins,
                                            seed_mask, shadow_pockets, smooth_histograms,
                                            working_grid)
from guidance_nodes.geometry.floor_frame import FloorPlane, invert_transform
from guidance_nodes.floor_plane import FloorEstimator
from guidance_nodes.paths import default_rig_file, real_data
from guidance_nodes.rig import DepthIntrinsics, FisheyeIntrinsics, Rig, load_rig


# ----------------------------------------------------------------------------- a rendered room

@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle: points with p[axis] == value inside [lo, hi] (world frame, z up)."""

    axis: int
    value: float
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    bgr: tuple[int, int, int]
    floor: bool = False
    table: bool = False       # the floor under it is seen but not walkable


BOX_XY = ((1.2, 0.3), (1.6, 0.8))      # footprint of the box, or of the table top
TABLE_XY = ((0.8, 0.1), (1.4, 0.7))   # inside the depth camera's view


def _cuboid(lo, hi, bgr, *, table: bool = False) -> list[Rect]:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    faces = []
    for axis in range(3):
        for value in (lo[axis], hi[axis]):
            a, b = lo.copy(), hi.copy()
            a[axis] = b[axis] = value
            faces.append(Rect(axis, float(value), tuple(a), tuple(b), bgr, table=table))
    return faces


def room_scene(*, box_bgr=(60, 60, 180), table: bool = False) -> list[Rect]:
    """A 3 m wide room, 6 m deep: beige tiled floor, blue side walls, a green end wall, the
    wearer, and a red box standing on the floor or a dark table top (legless) 0.7 m above it."""
    big = 50.0
    scene = [Rect(2, 0.0, (-big, -1.5, 0), (6, 1.5, 0), (120, 160, 190), floor=True),
             Rect(1, 1.5, (-big, 1.5, 0), (6, 1.5, 3), (200, 120, 60)),
             Rect(1, -1.5, (-big, -1.5, 0), (6, -1.5, 3), (190, 110, 70)),
             Rect(0, 6.0, (6, -1.5, 0), (6, 1.5, 3), (90, 150, 90))]
    # The wearer, whose body the chest-mounted fisheye sees at the bottom of its image circle.
    scene += _cuboid((-0.32, -0.14, 0.0), (-0.07, 0.14, 1.5), (70, 55, 45))
    if table:
        (x0, y0), (x1, y1) = TABLE_XY
        return scene + _cuboid((x0, y0, 0.66), (x1, y1, 0.7), (40, 50, 70), table=True)
    (x0, y0), (x1, y1) = BOX_XY
    return scene + _cuboid((x0, y0, 0.0), (x1, y1, 0.5), box_bgr)


def camera_to_world(pitch_deg: float, height_m: float) -> np.ndarray:
    """T_world_depth: the depth camera at height_m, pitched down, looking along world +x."""
    p = math.radians(pitch_deg)
    z = np.array([math.cos(p), 0.0, -math.sin(p)])
    x = np.array([0.0, -1.0, 0.0])
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    T[:3, 3] = (0.0, 0.0, height_m)
    return T


def _cast(origin: np.ndarray, dirs: np.ndarray, scene: list[Rect]) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit distance and rectangle index of each ray (inf, -1 when nothing is hit)."""
    t_best = np.full(len(dirs), np.inf)
    index = np.full(len(dirs), -1)
    for k, r in enumerate(scene):
        with np.errstate(divide='ignore', invalid='ignore'):
            t = (r.value - origin[r.axis]) / dirs[:, r.axis]
            hit = origin + t[:, None] * dirs
            inside = (t > 1e-6) & np.all((hit >= np.array(r.lo) - 1e-9) & (hit <= np.array(r.hi) + 1e-9), axis=1)
        better = inside & (t < t_best)
        t_best[better], index[better] = t[better], k
    return t_best, index


@dataclass
class Rendered:
    depth_m: np.ndarray
    bgr: np.ndarray
    truth: np.ndarray          # walkable floor seen by each fisheye pixel
    plane: FloorPlane          # true floor, depth frame
    under_table: np.ndarray    # fisheye pixels whose ray meets the floor under the table


def render(rig: Rig, scene: list[Rect], *, pitch_deg=45.0, height_m=1.3, seed=0) -> Rendered:
    T_world_depth = camera_to_world(pitch_deg, height_m)
    T_world_fisheye = T_world_depth @ invert_transform(rig.T_fisheye_depth)
    dm, fm = depth_model(rig.depth), fisheye_model(rig.fisheye)
    rays_d, _ = dm.pixel_rays()
    t, _ = _cast(T_world_depth[:3, 3], rays_d.reshape(-1, 3).astype(float) @ T_world_depth[:3, :3].T, scene)
    depth = (t * rays_d.reshape(-1, 3)[:, 2]).reshape(dm.height, dm.width).astype(np.float32)
    depth[~np.isfinite(depth) | (depth > rig.depth.max_range)] = np.nan
    rays_f, valid = fm.pixel_rays()
    dirs = np.nan_to_num(rays_f.reshape(-1, 3).astype(float)) @ T_world_fisheye[:3, :3].T
    t, index = _cast(T_world_fisheye[:3, 3], dirs, scene)
    index[~valid.ravel()] = -2
    with np.errstate(invalid='ignore'):
        hit = T_world_fisheye[:3, 3] + np.where(np.isfinite(t), t, 0.0)[:, None] * dirs
    colours = np.array([r.bgr for r in scene] + [(0, 0, 0), (230, 230, 230)], np.float32)   # [-2] outside, [-1] sky
    image = colours[index]
    on_floor = np.isin(index, [k for k, r in enumerate(scene) if r.floor])
    tiles = (np.floor(hit[:, 0] / 0.5) + np.floor(hit[:, 1] / 0.5)) % 2
    image[on_floor] *= (0.92 + 0.12 * tiles[on_floor])[:, None]
    image[index >= 0] += np.random.default_rng(seed).normal(0, 5.0, (np.count_nonzero(index >= 0), 3))
    under_table = np.zeros(len(index), bool)
    for r in (r for r in scene if r.table):
        under_table |= on_floor & np.all((hit[:, :2] >= np.array(r.lo[:2])) & (hit[:, :2] <= np.array(r.hi[:2])), axis=1)
    shape = (fm.height, fm.width)
    plane = FloorPlane.from_coefficients(*T_world_depth[2, :3], T_world_depth[2, 3])
    return Rendered(depth_m=depth, bgr=np.clip(image, 0, 255).astype(np.uint8).reshape(shape + (3,)),
                    truth=(on_floor & ~under_table).reshape(shape), plane=plane,
                    under_table=under_table.reshape(shape))


@pytest.fixture(scope='module')
def rig() -> Rig:
    return load_rig(default_rig_file())


@pytest.fixture(scope='module')
def room(rig) -> Rendered:
    return render(rig, room_scene())


@pytest.fixture(scope='module')
def expander(rig) -> FloorExpander:
    return FloorExpander(rig)


def _stage1(rig: Rig, depth_m: np.ndarray):
    result = FloorEstimator(depth_model(rig.depth)).process(depth_m, stamp_ns=1)
    assert result.plane is not None, result.reason
    return result


def _precision_recall(mask: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    hit = np.count_nonzero(mask & truth)
    return hit / max(np.count_nonzero(mask), 1), hit / max(np.count_nonzero(truth), 1)


def test_expansion_recovers_the_floor_of_a_rendered_room(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    result = expander.expand(room.bgr, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    precision, recall = _precision_recall(result.mask, room.truth)
    assert precision >= 0.98 and recall >= 0.95, (precision, recall)
    assert result.mask.shape == (rig.fisheye.height, rig.fisheye.width) and result.mask.dtype == bool
    assert result.a1_m2 > 1.0 and result.area_ratio > 2.0


def test_prepared_superpixels_give_the_same_floor_as_the_image(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    prepared = expander.prepare(room.bgr)
    from_image = expander.expand(room.bgr, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    from_prepared = expander.expand(prepared, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    assert np.array_equal(from_image.mask, from_prepared.mask) and from_prepared.mask.any()
    assert from_prepared.timings_ms['superpixels'] == prepared.prepare_ms > 0


def test_the_depth_half_and_the_image_half_give_the_floor_of_expand(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    whole = expander.expand(room.bgr, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    evidence = expander.depth_evidence(stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    halves = expander.expand_from(expander.prepare(room.bgr), evidence)
    assert np.array_equal(whole.mask, halves.mask) and halves.mask.any()
    assert halves.a1_m2 == whole.a1_m2 > 0 and evidence.seeds.any() and halves.timings_ms['seed'] > 0
    assert 'no floor plane' in expander.depth_evidence(None, stage1.floor_mask)
    assert 'the rig says' in expander.depth_evidence(stage1.plane, stage1.floor_mask[:100])


def test_prepare_refuses_an_image_of_another_size(expander):
    with pytest.raises(ValueError, match='the rig says'):
        expander.prepare(np.zeros((480, 640, 3), np.uint8))


def test_nothing_above_the_horizon_or_outside_the_image_circle(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    result = expander.expand(room.bgr, stage1.plane, stage1.floor_mask)
    rays, valid = fisheye_model(rig.fisheye).pixel_rays()
    n = stage1.plane.transformed(rig.T_fisheye_depth).normal
    cos_n = np.nan_to_num(rays @ n.astype(np.float32), nan=1.0)
    assert not np.any(result.mask & ~valid)
    # The mask is upscaled from the working grid: allow a pixel's slack at the horizon's margin.
    assert not np.any(result.mask & (cos_n > -math.sin(math.radians(0.5))))


def test_floor_under_obstacles_is_removed(rig, expander):
    # The floor under a table is seen, of the floor's colour, but not walkable.
    scene = render(rig, room_scene(table=True))
    stage1 = _stage1(rig, scene.depth_m)
    assert len(stage1.obstacle_points) > 500
    blind = expander.expand(scene.bgr, stage1.plane, stage1.floor_mask)
    seen = expander.expand(scene.bgr, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    under = scene.under_table
    assert np.count_nonzero(under) > 2000
    assert np.count_nonzero(blind.mask & under) > 0.8 * np.count_nonzero(under)
    assert np.count_nonzero(seen.mask & under) < 0.08 * np.count_nonzero(under)   # its edges may stay
    precision, recall = _precision_recall(seen.mask, scene.truth)
    assert precision > 0.98 and recall > 0.9, (precision, recall)


def test_bad_inputs_give_an_empty_mask_and_a_reason(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    full = (rig.fisheye.height, rig.fisheye.width)
    cases = [
        (room.bgr[:480, :640], stage1.plane, stage1.floor_mask, 'the rig says 1280x960'),
        (room.bgr, None, stage1.floor_mask, 'no floor plane'),
        (room.bgr, stage1.plane, stage1.floor_mask[:100], 'depth floor mask is'),
        (room.bgr, stage1.plane, np.zeros_like(stage1.floor_mask), 'covers no superpixel'),
    ]
    for bgr, plane, mask, why in cases:
        result = expander.expand(bgr, plane, mask)
        assert result.mask.shape == full and not result.mask.any()
        assert why in result.reason


def test_inputs_are_not_modified(rig, room, expander):
    stage1 = _stage1(rig, room.depth_m)
    bgr, mask, obstacles = room.bgr.copy(), stage1.floor_mask.copy(), stage1.obstacle_points.copy()
    expander.expand(room.bgr, stage1.plane, stage1.floor_mask, obstacle_points=stage1.obstacle_points)
    np.testing.assert_array_equal(bgr, room.bgr)
    np.testing.assert_array_equal(mask, stage1.floor_mask)
    np.testing.assert_array_equal(obstacles, stage1.obstacle_points)


def test_a_two_coloured_floor_keeps_both_colours(rig):
    # Left half of the floor carpet-red, right half beige; the depth camera sees both halves.
    scene = room_scene()
    scene[0] = Rect(2, 0.0, (-50, -1.5, 0), (6, 0.0, 0), (120, 160, 190), floor=True)
    scene.insert(1, Rect(2, 0.0, (-50, 0.0, 0), (6, 1.5, 0), (70, 60, 170), floor=True))
    room2 = render(rig, scene)
    stage1 = _stage1(rig, room2.depth_m)
    result = FloorExpander(rig).expand(room2.bgr, stage1.plane, stage1.floor_mask,
                                       obstacle_points=stage1.obstacle_points)
    precision, recall = _precision_recall(result.mask, room2.truth)
    assert precision >= 0.97 and recall >= 0.93, (precision, recall)


def test_a_band_of_floor_noise_just_over_the_obstacle_threshold_does_not_cut_the_floor(rig, room):
    # Far floor points lifted 6 cm by depth noise or a slightly tilted plane become 'obstacles' in
    # stage 1; a band of them across the room must not cut off the floor beyond it, while the
    # box (0.5 m tall) stays out.
    stage1 = _stage1(rig, room.depth_m)
    up = np.sign(np.median(stage1.plane.signed_distance(stage1.obstacle_points))) * stage1.plane.normal
    floor = stage1.floor_points[np.isfinite(stage1.floor_points).all(axis=1)]
    ahead = floor[np.abs(np.linalg.norm(floor, axis=1) - 2.6) < 0.15]
    assert len(ahead) > 200
    band = ahead + 0.06 * up
    obstacles = np.concatenate([stage1.obstacle_points, band]).astype(np.float32)
    masks = {h: FloorExpander(rig, options=ExpansionOptions(obstacle_min_height_m=h)).expand(
        room.bgr, stage1.plane, stage1.floor_mask, obstacle_points=obstacles).mask for h in (0.0, 0.07)}
    kept = {h: np.count_nonzero(m & room.truth) / np.count_nonzero(room.truth) for h, m in masks.items()}
    assert kept[0.07] >= 0.95 and kept[0.07] > kept[0.0] + 0.01, kept
    precision, _ = _precision_recall(masks[0.07], room.truth)
    assert precision >= 0.98


def test_enclosed_holes_fill_only_free_pockets_inside_the_floor():
    mask = np.zeros((60, 80), bool)
    mask[10:50, 10:70] = True
    mask[20:25, 20:25] = False      # a free pocket: joins
    mask[20:25, 40:45] = False      # a pocket with an obstacle pixel: stays out
    mask[40:50, 60:70] = False      # a notch open to the outside: stays out
    mask[30:45, 15:35] = False      # a pocket larger than allowed: stays out
    fillable = np.ones_like(mask)
    fillable[22, 42] = False
    holes = enclosed_holes(mask, fillable, max_fraction=0.01)
    assert holes[20:25, 20:25].all()
    assert not holes[20:25, 40:45].any() and not holes[40:50, 60:70].any() and not holes[30:45, 15:35].any()
    assert not np.any(holes & mask)
    assert not enclosed_holes(np.zeros_like(mask), fillable, max_fraction=0.01).any()


def test_border_band_adds_only_floor_coloured_pixels_next_to_the_floor():
    mask = np.zeros((40, 40), bool)
    mask[10:30, 10:20] = True
    colour_ok = np.zeros_like(mask)
    colour_ok[:, 20:] = True        # right of the floor: floor-coloured
    band = border_band(mask, colour_ok, 2)
    assert band[10:30, 20:22].all() and not band[:, 22:].any()
    assert not band[:, :10].any()   # left of it: another colour


def _hsv_pixels(*hsv: tuple[int, int, int]) -> np.ndarray:
    return np.array(hsv, np.uint8).reshape(1, -1, 3)


def test_colour_bins_keep_hue_saturation_and_a_coarse_tint_for_greyish_pixels():
    o = ExpansionOptions(hue_bins=16, saturation_bins=8, achromatic_value_bins=8, achromatic_tint_bins=4,
                         achromatic_saturation_max=40, achromatic_tint_saturation_min=16, achromatic_value_min=40)
    bins, n = colour_bins(_hsv_pixels((100, 200, 200), (100, 30, 120), (20, 30, 120), (20, 5, 120),
                                      (100, 5, 120), (100, 200, 20), (100, 30, 200)), o)
    b = bins.ravel().tolist()
    assert n == n_colour_bins(o) == 128 + 8 * 5
    assert b[0] == (100 * 16 // 180) * 8 + 200 * 8 // 256          # chromatic: hue-saturation bin
    assert all(x >= 128 for x in b[1:])                              # the others are achromatic
    assert b[1] != b[2]                                              # bluish and beige greys differ
    assert b[3] == b[4] == 128 + (120 * 8 // 256) * 5                # plain greys: brightness alone
    assert b[5] == 128                                               # too dark for a tint or a hue
    assert b[6] != b[1] and (b[6] - 128) % 5 == (b[1] - 128) % 5     # same tint, brighter
    plain, n_plain = colour_bins(_hsv_pixels((100, 30, 120), (20, 30, 120)), ExpansionOptions(achromatic_tint_bins=0))
    assert n_plain == 136 and plain[0, 0] == plain[0, 1]             # without tints, as the paper's H-S + grey


def test_smoothed_histograms_keep_their_mass_and_forgive_a_one_bin_shift():
    o = ExpansionOptions(bin_smoothing=0.2)
    n = n_colour_bins(o)
    hist = np.zeros((3, n), np.float32)
    hist[0, 128 + 3 * 5] = 1.0                 # a grey of brightness level 3
    hist[1, 128 + 4 * 5] = 1.0                 # a shade brighter
    hist[2, 5 * 8 + 3] = 1.0                   # a colour
    smooth = smooth_histograms(hist, o)
    assert np.allclose(smooth.sum(axis=1), 1.0) and np.all(smooth >= 0)
    bhatta = np.sqrt(smooth) @ np.sqrt(smooth).T
    assert 0.3 < bhatta[0, 1] < 0.9 and bhatta[0, 2] < 1e-6      # the shade is near; the colour is not
    assert np.array_equal(smooth_histograms(hist, ExpansionOptions(bin_smoothing=0.0)), hist)


def test_seed_mask_marks_the_fisheye_pixels_of_the_depth_floor(rig, room):
    dm, fm = depth_model(rig.depth), fisheye_model(rig.fisheye)
    points = dm.backproject(room.depth_m)
    with np.errstate(invalid='ignore'):
        depth_floor = np.abs(room.plane.signed_distance(points.reshape(-1, 3))).reshape(room.depth_m.shape) < 0.02
    grid = working_grid(fm, 2)
    seeds = seed_mask(depth_floor, dm, room.plane, rig, fm, grid)
    # The forward way: every depth floor pixel's point projected into the fisheye.
    p = points[depth_floor]
    uv, ok = fm.project((rig.R @ p.T).T + rig.t)
    rc = np.floor((uv[ok][:, ::-1] + 0.5) / 2).astype(int)
    forward = np.zeros(grid.shape, bool)
    forward[np.clip(rc[:, 0], 0, grid.shape[0] - 1), np.clip(rc[:, 1], 0, grid.shape[1] - 1)] = True
    truth = cv2.resize(room.truth.view(np.uint8), grid.shape[::-1], interpolation=cv2.INTER_NEAREST).astype(bool)
    assert seeds.sum() > 500
    assert np.count_nonzero(seeds & forward) >= 0.95 * np.count_nonzero(forward)   # all of it ...
    assert np.count_nonzero(seeds & truth) >= 0.98 * np.count_nonzero(seeds)       # ... and floor only
    assert not seed_mask(np.zeros_like(depth_floor), dm, room.plane, rig, fm, grid).any()


def test_a_sunlit_patch_on_a_grey_floor_between_grey_walls_stays_floor(rig):
    # Grey floor, grey walls (colour cannot tell them apart, the watershed decides) and a bright
    # sunlit patch on the near floor beside the wearer, whose strong edges the watershed meets.
    scene = room_scene()
    scene[0] = Rect(2, 0.0, (-50, -1.5, 0), (6, 1.5, 0), (150, 150, 150), floor=True)
    scene[1] = Rect(1, 1.5, (-50, 1.5, 0), (6, 1.5, 3), (165, 165, 165))
    scene[2] = Rect(1, -1.5, (-50, -1.5, 0), (6, -1.5, 3), (165, 165, 165))
    scene.insert(1, Rect(2, 0.001, (0.1, 0.2, 0.001), (0.9, 1.5, 0.001), (240, 240, 240), floor=True))
    lit = render(rig, scene)
    stage1 = _stage1(rig, lit.depth_m)
    patch = lit.truth & (lit.bgr.min(axis=2) > 215)
    assert np.count_nonzero(patch) > 5000
    for options in (ExpansionOptions(), ExpansionOptions(watershed_near_m=0.0, fill_holes=False, border_band_px=0)):
        result = FloorExpander(rig, options=options).expand(lit.bgr, stage1.plane, stage1.floor_mask,
                                                            obstacle_points=stage1.obstacle_points)
        precision, recall = _precision_recall(result.mask, lit.truth)
        assert precision >= 0.97 and recall >= 0.95, (options, precision, recall)
        assert np.count_nonzero(result.mask & patch) >= 0.9 * np.count_nonzero(patch)


# ----------------------------------------------------------------------------- a real fisheye

KOMATSU = real_data('ocam_corridor_komatsu')
# The stated plane: the camera looks horizontally (horizon through the image centre) 0.6 m above
# the floor (from the end door: 2.0 m tall, its foot 13.5 deg below and top 31.5 deg above the
# horizon give h / (2 - h) = tan 13.5 / tan 31.5).
KOMATSU_HEIGHT_M = 0.6
# Hand-picked pixels (u, v) of the 1600x1600 image.
KOMATSU_FLOOR = [(800, 1100), (600, 1250), (1000, 1250), (760, 960), (1150, 1150), (400, 1150), (1300, 1000)]
KOMATSU_NOT_FLOOR = [(780, 700), (1050, 720), (460, 700), (200, 800), (800, 300), (1420, 700)]


def _komatsu_rig() -> Rig:
    """The real fisheye, with a virtual depth camera pitched 50 deg down beside it as the seed's source."""
    depth = DepthIntrinsics('camera_depth_optical_frame', 640, 480, 570.3, 570.3, 319.5, 239.5, 0.001, 0.5, 4.0)
    fisheye = FisheyeIntrinsics('fisheye_optical_frame', 1600, 1600, 185.0, 'ocam',
                                ocam_file=KOMATSU / 'calib_results_0.txt')
    a = math.radians(50.0)
    R = np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])
    return Rig(depth=depth, fisheye=fisheye, R=R, t=np.zeros(3))


@pytest.mark.skipif(not KOMATSU.is_dir(), reason=f'real data folder {KOMATSU} is absent')
def test_real_fisheye_corridor_expands_over_the_floor_and_stops_at_doors(tmp_path):
    rig = _komatsu_rig()
    bgr = cv2.imread(str(KOMATSU / 'img0.jpg'))
    plane_fisheye = FloorPlane(normal=np.array([0.0, -1.0, 0.0]), offset=KOMATSU_HEIGHT_M)
    plane_depth = plane_fisheye.transformed(invert_transform(rig.T_fisheye_depth))
    seed = np.ones((480, 640), bool)   # the virtual depth camera sees only floor, 0.2-1.2 m ahead
    result = FloorExpander(rig).expand(bgr, plane_depth, seed)
    _komatsu_evidence(tmp_path, bgr, result)
    assert not result.reason
    floor_hits = [bool(result.mask[v, u]) for u, v in KOMATSU_FLOOR]
    wrong = [(u, v) for u, v in KOMATSU_NOT_FLOOR if result.mask[v, u]]
    assert sum(floor_hits) >= len(KOMATSU_FLOOR) - 1, floor_hits
    assert not wrong, f'doors or walls taken for floor at {wrong}'
    assert result.area_ratio > 5


def _komatsu_evidence(folder: Path, bgr: np.ndarray, result) -> None:
    image = bgr.copy()
    image[result.mask] = (0.55 * image[result.mask] + (0, 110, 0)).astype(np.uint8)
    for (u, v), colour in [(p, (0, 255, 0)) for p in KOMATSU_FLOOR] + [(p, (0, 0, 255)) for p in KOMATSU_NOT_FLOOR]:
        cv2.circle(image, (u, v), 12, colour, 4)
    cv2.putText(image, f'A1 {result.a1_m2:.1f} m2  A2 {result.a2_m2:.1f} m2  AR {result.area_ratio:.1f}',
                (40, 60), cv2.FONT_HERSHEY_SIMPLEX, 1.6, (0, 0, 255), 3)
    cv2.imwrite(str(folder / 'expansion_komatsu.png'), cv2.resize(image, (800, 800), interpolation=cv2.INTER_AREA))


def test_border_completion_keeps_to_the_far_floor_ahead(rig, room):
    """Completing refused border superpixels far ahead adds no false floor to the rendered room."""
    stage1 = _stage1(rig, room.depth_m)
    masks = {}
    for on in (False, True):
        expander = FloorExpander(rig, options=ExpansionOptions(border_completion=on))
        masks[on] = expander.expand(room.bgr, stage1.plane, stage1.floor_mask,
                                    obstacle_points=stage1.obstacle_points).mask
    precision, recall = _precision_recall(masks[True], room.truth)
    assert precision >= 0.98 and recall >= _precision_recall(masks[False], room.truth)[1] - 0.01, (precision, recall)


def test_shadow_pockets_fill_a_darker_pocket_of_the_floor_colour_enclosed_by_floor_and_wearer():
    h, w = 60, 80
    small = np.full((h, w, 3), (90, 120, 160), np.uint8)          # a beige floor
    mask = np.ones((h, w), bool)
    hidden = np.zeros((h, w), bool)
    hidden[50:, 30:50] = True                                      # the wearer, at the bottom
    mask[hidden] = False
    shadow = np.zeros((h, w), bool)
    shadow[35:50, 32:48] = True                                    # touching the wearer
    small[shadow] = (63, 84, 112)                                  # 0.7 of the floor's brightness
    box = np.zeros((h, w), bool)
    box[10:20, 10:20] = True
    small[box] = (160, 120, 90)                                    # a bluish object: another colour
    wall = np.zeros((h, w), bool)
    wall[:8, 55:70] = True
    small[wall] = (63, 84, 112)                                    # floor-coloured, but open to the top
    mask &= ~(shadow | box | wall)
    fillable = ~hidden
    options = ExpansionOptions()
    filled = shadow_pockets(mask, fillable, hidden, small, options, max_px=h * w)
    assert filled[shadow].all()
    assert not filled[box].any() and not filled[wall].any() and not filled[mask].any()
    assert not shadow_pockets(mask, fillable, hidden, small, options, max_px=100).any()   # too large
    open_bottom = fillable & ~(np.arange(h)[:, None] >= 45)        # the near floor ends above the wearer
    assert not shadow_pockets(mask, open_bottom, None, small, options, max_px=h * w)[shadow].any()
    inputs = (mask.copy(), small.copy())
    shadow_pockets(mask, fillable, hidden, small, options, max_px=h * w)
    assert np.array_equal(inputs[0], mask) and np.array_equal(inputs[1], small)
