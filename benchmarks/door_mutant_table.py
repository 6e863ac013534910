# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The table of benchmarks/door_mutants.py: each mutant removes ONE check of the door pipeline.

A mutant names a module of guidance_nodes/doors/, an exact snippet of it (found exactly once) and
its replacement (a refusal made to pass, a threshold made vacuous). When the door code changes,
the table changes with it: a snippet that no longer matches stops the run.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    id: str  # noqa: A003  (the mutant's name in the table and on the command line)
    module: str        # file name under guidance_nodes/doors/
    removes: str       # the check it removes, in words
    old: str           # exact source snippet (found exactly once in the module)
    new: str           # its replacement


def _off(module: str, id_: str, removes: str, condition: str) -> Mutant:
    """Return the mutant that makes the `if <condition>:` line (one refusal) never true."""
    indent = condition[:len(condition) - len(condition.lstrip())]
    return Mutant(id_, module, removes, f'{condition}:', f'{indent}if False:')


V, H, W, T = 'verification.py', 'hypotheses.py', 'wall_check.py', 'tracker.py'
OL, OV, CR, WF = 'one_line.py', 'one_line_verify.py', 'cross_ratio.py', 'wall_foot.py'
MUTANTS: tuple[Mutant, ...] = (
    # -- verification.py: the region between the jambs
    _off(
        V, 'verify.too_oblique',
        'TOO_OBLIQUE: door between the insets narrower than min_visible_width_m',
        '    if width_m - inset_a - inset_b < o.min_visible_width_m'),
    _off(
        V, 'verify.outside_fisheye',
        'OUTSIDE_FISHEYE: door below door_height_min_m not all in the image (min_seen_share)',
        '    if texture.seen[block(rows_between(z, 0.0, o.door_height_min_m), inside)].mean() <'
        ' o.min_seen_share'),
    # -- the top edge
    Mutant(
        'verify.top_height_min', V,
        'TOP_EDGE_HEIGHT, lower bound: top edge below door_height_min_m',
        '    if not o.door_height_min_m <= height <= o.door_height_max_m:',
        '    if not height <= o.door_height_max_m:'),
    Mutant(
        'verify.top_height_max', V,
        'TOP_EDGE_HEIGHT, upper bound: top edge above door_height_max_m',
        '    if not o.door_height_min_m <= height <= o.door_height_max_m:',
        '    if not o.door_height_min_m <= height:'),
    Mutant(
        'verify.min_top_step', V, 'min_top_step: any step of the row profile is a top edge',
        "if step[k] >= o.min_top_step else float('nan')", "if step[k] >= 0.0 else float('nan')"),
    Mutant(
        'verify.top_not_at_border', V, 'top edge never against the image border (both bands seen)',
        '    i = i[seen_bands[i - band + 1] & seen_bands[i + 1]]   # never an edge against the'
        ' image border', '    pass'),
    _off(
        V, 'verify.top_sharp',
        'TOP_EDGE_NOT_SHARP: sharp top edge (min_top_edge_share of the columns)',
        '    if sharp < o.min_top_edge_share'),
    Mutant(
        'verify.top_step_share', V,
        'top_edge_step_share: a column steps sharply with any step at all',
        'return float((best >= o.top_edge_step_share * broad).mean())',
        'return float((best >= 0.0).mean())'),
    _off(
        V, 'verify.above_unseen', 'ABOVE_UNSEEN: wall above the top edge seen (min_above_seen_m)',
        '    if above.sum() * o.texture_step_m < o.min_above_seen_m'),
    _off(
        V, 'verify.change_at_top',
        'NO_CHANGE_AT_TOP: wall above of another colour than the door top',
        '    if above_contrast < o.above_contrast_share * o.min_wall_contrast'),
    # -- the wall beside
    _off(
        V, 'verify.wall_continues', 'WALL_ENDS_AT_TOP: wall beside runs on past the top edge',
        '    if not _wall_continues_beside(texture, width_m, height_m, o)'),
    Mutant(
        'verify.wall_continues_unseen', V,
        'WALL_ENDS_AT_TOP: a side not seen past the top edge counts as running on',
        '        if lower is None or upper is None:\n            continue',
        '        if lower is None or upper is None:\n            return True'),
    _off(
        V, 'verify.same_as_wall',
        'SAME_AS_WALL: door differs from the wall beside it (min_wall_contrast)',
        '    if max(contrasts) < o.min_wall_contrast'),
    _off(
        V, 'verify.continues_beside_jamb',
        'CONTINUES_BESIDE_JAMB: jamb colour continuation (weaker side)',
        '    if min(contrasts) < o.min_side_contrast_share * o.min_wall_contrast'),
    Mutant(
        'verify.min_side_seen', V,
        'min_side_seen: a side mostly outside the fisheye is still compared',
        '        if cols.sum() < o.min_side_columns or texture.seen[block(rows, cols)].mean() <'
        ' o.min_side_seen:', '        if cols.sum() < o.min_side_columns:'),
    # -- the body
    _off(
        V, 'verify.uniform', 'NOT_UNIFORM: uniform region, every row one colour (min_row_share)',
        '    if uniform < o.min_row_share'),
    Mutant(
        'verify.uniform_worst_row', V, 'NOT_UNIFORM judged on the best row instead of the worst',
        'axis=1).min() / spread_sq.shape[1])', 'axis=1).max() / spread_sq.shape[1])'),
    _off(
        V, 'verify.to_floor',
        'NOT_TO_FLOOR: region unlike the wall in min_distinct_rows of its rows',
        '    if distinct_share < o.min_distinct_rows'),
    _off(
        V, 'verify.junction',
        'NO_JUNCTION: floor-wall junction at the wall line (min_junction_contrast)',
        '    if junction < o.min_junction_contrast'),
    Mutant(
        'verify.junction_weaker_side', V,
        'NO_JUNCTION judged on the stronger side instead of the weaker',
        "    return min(steps) if steps else float('inf')",
        "    return max(steps) if steps else float('inf')"),
    _off(
        V, 'verify.colour_jump',
        'COLOUR_JUMP: colour jump at a sill inside a panel (max_body_step)',
        "    if kind == 'panel' and jump > o.max_body_step"),
    # -- hypotheses.py: which line pairs become hypotheses
    Mutant(
        'hyp.line_distance', H, 'max_distance_m: lines measured further away are not paired',
        '    near = [line for line in lines if line.distance_m <= options.max_distance_m]',
        '    near = list(lines)'),
    Mutant(
        'hyp.width_min', H, 'width_min_m: feet narrower than a door',
        '    if not o.width_min_m <= width <= o.width_max_m:', '    if not width <= o.width_max_m:'
    ),
    Mutant(
        'hyp.width_max', H, 'width_max_m: feet wider than a door',
        '    if not o.width_min_m <= width <= o.width_max_m:', '    if not o.width_min_m <= width:'
    ),
    _off(
        H, 'hyp.feet_distance', 'max_distance_m: feet on the fitted wall further away',
        '    if max(math.hypot(*(a - view.camera_xy)), math.hypot(*(b - view.camera_xy))) >'
        ' o.max_distance_m'),
    Mutant(
        'hyp.fit_min_points', H, 'fit_min_points: a wall line through a handful of points',
        '        if len(near) < min_points or len(near) < min_share * len(points):',
        '        if len(near) < min_share * len(points):'),
    Mutant(
        'hyp.fit_min_share', H, 'fit_min_share: a wall line through a ragged boundary',
        '        if len(near) < min_points or len(near) < min_share * len(points):',
        '        if len(near) < min_points:'),
    Mutant(
        'hyp.occluding', H,
        'OCCLUDING_JAMB: occluding line (either jamb the edge of something in front)',
        '        if side:\n            refused = Rejection.OCCLUDING_JAMB',
        '        if False:\n            refused = Rejection.OCCLUDING_JAMB'),
    Mutant(
        'hyp.occluding_right', H, 'OCCLUDING_JAMB for the right jamb (left only checked)',
        "        side = occluding(view, boundary, left.col - window, *wall, o) and 'left' \\\n"
        "            or occluding(view, boundary, right.col + window, *wall, o) and 'right'",
        "        side = occluding(view, boundary, left.col - window, *wall, o) and 'left'"),
    Mutant(
        'hyp.occluding_left', H, 'OCCLUDING_JAMB for the left jamb (right only checked)',
        "        side = occluding(view, boundary, left.col - window, *wall, o) and 'left' \\\n"
        "            or occluding(view, boundary, right.col + window, *wall, o) and 'right'",
        "        side = occluding(view, boundary, right.col + window, *wall, o) and 'right'"),
    # -- wall_check.py: one margin's verdict
    Mutant(
        'wall.margin_seen', W, 'min_margin_seen: a margin mostly without boundary is judged',
        '    if len(delta) < MIN_COLUMNS or share(seen) < options.min_margin_seen:',
        '    if len(delta) < MIN_COLUMNS:'),
    Mutant(
        'wall.margin_on_wall', W, 'min_margin_on_wall: share of a margin on the wall line',
        '    if share(on) >= options.min_margin_on_wall and \\', '    if share(on) >= 0.0 and \\'),
    Mutant(
        'wall.margin_spread', W,
        'min_margin_spread: on-wall points bunched at the jamb (a corner)',
        '            spread >= options.min_margin_spread * (options.margin_m -'
        ' options.margin_gap_m):', '            spread >= 0.0:'),
    _off(
        W, 'wall.margin_behind_verdict', 'min_margin_behind: a margin behind the line is BEHIND',
        '    if share(d > tol) >= options.min_margin_behind'),
    # -- the pair's wall check
    _off(
        W, 'wall.incidence', 'INCIDENCE: wall seen too obliquely (max_incidence_deg)',
        '    if incidence > options.max_incidence_deg'),
    _off(
        W, 'wall.along_error',
        'ALONG_ERROR: position along the wall too uncertain (max_along_error_m)',
        '    if along_error > options.max_along_error_m'),
    _off(
        W, 'wall.margin_behind', 'MARGIN_BEHIND: a margin behind the wall line (wardrobe)',
        '        if verdict is Margin.BEHIND'),
    _off(
        W, 'wall.margin_off', 'MARGIN_OFF: a margin neither on, behind nor in front',
        '        if verdict is Margin.MIXED'),
    _off(
        W, 'wall.no_wall_beside', 'NO_WALL_BESIDE: no margin on the wall line',
        '    if Margin.WALL not in verdicts'),
    _off(
        W, 'wall.too_narrow', 'TOO_NARROW: fewer than MIN_COLUMNS view columns between the jambs',
        '    if len(inside) < MIN_COLUMNS'),
    _off(
        W, 'wall.inside_unseen',
        'INSIDE_UNSEEN: boundary between the jambs seen (min_inside_seen)',
        '    if share(seen) < o.min_inside_seen'),
    _off(
        W, 'wall.in_front', 'IN_FRONT: something in front of the wall between the jambs',
        '    if in_front > o.max_inside_in_front'),
    _off(
        W, 'wall.not_straight',
        "NOT_STRAIGHT: a closed door's bottom on the line (min_inside_on_wall)",
        "    if variant == 'inner' and on_line < o.min_inside_on_wall"),
    # -- one_line.py: the One-line wall check
    _off(
        OL, 'one.line_distance',
        'max_distance_m: a jamb line measured further away gives hypotheses',
        '        if not line.distance_m <= options.max_distance_m'),
    Mutant(
        'one.foot_distance', OL, 'max_distance_m: a jamb foot on the wall further away',
        '        if foot is None or math.hypot(*(foot - view.camera_xy)) >'
        ' options.max_distance_m:', '        if foot is None:'),
    Mutant(
        'one.wall_cover', OL,
        'wall_cover_px: a fitted wall that does not cover the jamb and its door side',
        '    out = [(w.point_xy, w.direction_xy) for w in walls if w.first_col <= lo and hi <='
        ' w.last_col]', '    out = [(w.point_xy, w.direction_xy) for w in walls]'),
    _off(
        OL, 'one.view_of_wall',
        'INCIDENCE / ALONG_ERROR: the wall seen squarely enough at the jamb', '    if refused'),
    _off(
        OL, 'one.wall_beside', 'NO_WALL_BESIDE: wall (or a corner) on the outer side of the jamb',
        '    if verdict is not Margin.WALL and not corner'),
    _off(
        OL, 'one.corner_covers', 'corner: the other wall covers the outer side',
        '        if not w.first_col <= mid <= w.last_col'),
    _off(
        OL, 'one.corner_turn', 'corner: the other wall turns by at least MIN_CORNER_DEG',
        '        if abs(float(w.direction_xy @ along)) > math.cos(math.radians(MIN_CORNER_DEG))'),
    Mutant(
        'one.corner_gap', OL, 'corner_gap_m: the other wall meets this one near the foot',
        '        if meet is not None and math.hypot(*(meet - foot)) <= one_line.corner_gap_m:',
        '        if meet is not None:'),
    Mutant(
        'one.inside_unseen', OL,
        'INSIDE_UNSEEN: boundary in the door beside the jamb seen (min_inside_seen)',
        '    if len(inside) < 2 or share(seen) < o.min_inside_seen:', '    if len(inside) < 2:'),
    _off(
        OL, 'one.in_front',
        'IN_FRONT: nothing in front of the wall near the jamb, on the door side',
        '    if in_front > o.max_inside_in_front'),
    _off(
        OL, 'one.occluding', 'OCCLUDING_JAMB: the jamb no edge of something in front of the wall',
        '    if not corner and occluding(view, boundary, cols, foot, along, o)'),
    # -- one_line_verify.py: the region along the wall
    _off(
        OV, 'olv.screen',
        'the coarse screen: a narrow or endless region refused on the coarse texture',
        '    if width < o.min_visible_m - coarse.texture_step_m or end == REACH'),
    Mutant(
        'olv.occluded_end', OV,
        "OCCLUDED: a region's end with the floor in front past it is no far jamb",
        '    end = OCCLUDED if end == EDGE and jamb.occluded_at(width) else end', '    end = end'),
    Mutant(
        'olv.end_unseen', OV,
        'UNSEEN: a region ending out of the fisheye counts as a far jamb seen',
        '    return float(s[k]) - step / 2, (UNSEEN if not seen[k:k + run].any() else EDGE)',
        '    return float(s[k]) - step / 2, EDGE'),
    Mutant(
        'olv.like_seen', OV,
        "the region runs only over columns seen from floor to above a door's top",
        '    like = seen & (np.linalg.norm(colours - colour, axis=1) <='
        ' verify_options.colour_tolerance)',
        '    like = np.linalg.norm(colours - colour, axis=1) <= verify_options.colour_tolerance'),
    Mutant(
        'olv.min_visible', OV, 'REGION_WIDTH: region seen narrower than min_visible_m',
        '    if width < o.min_visible_m or too_wide or (end == EDGE and width < h.width_min_m):',
        '    if too_wide or (end == EDGE and width < h.width_min_m):'),
    Mutant(
        'olv.too_wide', OV, 'REGION_WIDTH: region wider than the widest door (either end)',
        '    if width < o.min_visible_m or too_wide or (end == EDGE and width < h.width_min_m):',
        '    if width < o.min_visible_m or (end == EDGE and width < h.width_min_m):'),
    Mutant(
        'olv.width_min', OV, 'REGION_WIDTH: far jamb seen, width below width_min_m',
        '    if width < o.min_visible_m or too_wide or (end == EDGE and width < h.width_min_m):',
        '    if width < o.min_visible_m or too_wide:'),
    Mutant(
        'olv.widest_door', OV, 'REGION_WIDTH: far jamb seen, width above width_max_m',
        '    too_wide = width > (h.width_max_m if end == EDGE else o.max_unknown_width_m)',
        "    too_wide = width > (float('inf') if end == EDGE else o.max_unknown_width_m)"),
    Mutant(
        'olv.unknown_width', OV,
        'REGION_WIDTH: far end not seen, seen wider than max_unknown_width_m',
        '    too_wide = width > (h.width_max_m if end == EDGE else o.max_unknown_width_m)',
        "    too_wide = width > (h.width_max_m if end == EDGE else float('inf'))"),
    _off(
        OV, 'olv.beside_only_seen',
        "far end not seen: the wall past the region's seen width is not 'beside'",
        '    if end != EDGE'),
    _off(
        OV, 'olv.verify', "verify(): the Two-line verification's checks on the region",
        '    if not v.ok'),
    Mutant(
        'olv.cross_ratio_range', OV, "CROSS_RATIO: the cross-ratio height is a door's (and known)",
        '    if not (low - o.cross_ratio_tolerance_m <= cr <= high +'
        ' o.cross_ratio_tolerance_m) \\', '    if False \\'),
    Mutant(
        'olv.cross_ratio_agree', OV, "CROSS_RATIO: the cross-ratio height agrees with the wall's",
        '            or abs(cr - height_m) > o.cross_ratio_tolerance_m:', '            or False:'),
    _off(
        OV, 'olv.floor_contact', 'FLOOR_CONTACT: the region reaches the floor (floor_contact_m)',
        '    if contact > o.floor_contact_m'),
    Mutant(
        'olv.contact_share', OV,
        'contact_share: a row with any region pixel counts as floor contact',
        '    full = mask[:, cols].mean(axis=1) >= o.contact_share',
        '    full = mask[:, cols].mean(axis=1) > 0.0'),
    Mutant(
        'olv.aspect_min', OV, 'ASPECT: oriented box less tall than aspect[0]',
        '    if not o.aspect[0] <= aspect <= o.aspect[1] or tilt > o.max_tilt_deg:',
        '    if not aspect <= o.aspect[1] or tilt > o.max_tilt_deg:'),
    Mutant(
        'olv.aspect_max', OV, 'ASPECT: oriented box taller than aspect[1]',
        '    if not o.aspect[0] <= aspect <= o.aspect[1] or tilt > o.max_tilt_deg:',
        '    if not o.aspect[0] <= aspect or tilt > o.max_tilt_deg:'),
    Mutant(
        'olv.tilt', OV, 'ASPECT: oriented box tilted more than max_tilt_deg',
        '    if not o.aspect[0] <= aspect <= o.aspect[1] or tilt > o.max_tilt_deg:',
        '    if not o.aspect[0] <= aspect <= o.aspect[1]:'),
    Mutant(
        'olv.mask_door_rows', OV, "region mask: only rows whose colour is near the region's",
        '    mask = (near & texture.seen & (rows & door_rows)[:, None] & cols[None,'
        ' :]).astype(np.uint8)',
        '    mask = (near & texture.seen & rows[:, None] & cols[None, :]).astype(np.uint8)'),
    Mutant(
        'olv.mask_near', OV, "region mask: only pixels near their row's colour",
        '    mask = (near & texture.seen & (rows & door_rows)[:, None] & cols[None,'
        ' :]).astype(np.uint8)',
        '    mask = (texture.seen & (rows & door_rows)[:, None] & cols[None, :]).astype(np.uint8)'
    ),
    # -- cross_ratio.py
    Mutant(
        'cr.foot_below_horizon', CR, 'NaN unless the foot is seen below the horizon',
        '    if not t_a < 0 or not t_c > t_a:', '    if not t_c > t_a:'),
    Mutant(
        'cr.point_above_foot', CR, 'NaN unless the point is above the foot',
        '    if not t_a < 0 or not t_c > t_a:', '    if not t_a < 0:'),
    # -- wall_foot.py: the guards that keep the refined boundary (and walls) honest
    Mutant(
        'foot.floor_colour', WF, 'floor_tolerance: the climb goes on only over the floor colour',
        '    floorlike = (cv2.max(cv2.max(b, g), r) <= options.floor_tolerance).astype(np.uint8)',
        '    floorlike = (cv2.max(cv2.max(b, g), r) <= 255).astype(np.uint8)'),
    Mutant(
        'foot.search_limit', WF,
        'max_gain_m: a climb past its search limit keeps the mask boundary',
        '    moved = finite & (junction < boundary.row) & (junction >= np.nan_to_num(limit,'
        ' nan=np.inf)) \\', '    moved = finite & (junction < boundary.row) \\'),
    Mutant(
        'foot.valid', WF, 'the junction inside the fisheye image (view.valid)',
        '        & view.valid[np.clip(junction - 1, 0, None), cols]', '        & True'),
    Mutant(
        'foot.agree', WF, 'agree_rows: a column moving unlike its neighbours does not move',
        '    moved &= ~unlike', '    pass'),
    Mutant(
        'foot.left_behind', WF, 'a column left behind where its neighbours moved is unknown (NaN)',
        '    new_rows = np.where(finite & unlike & (typical > options.agree_rows), np.nan,'
        ' new_rows)', '    pass'),
    # (_best_wall's own `inlier[best].sum() < min_wall_columns` is left out: with fewer inliers the
    # refit cannot run, and _stretch refuses the same columns; removing it changes nothing.)
    _off(
        WF, 'foot.run_min_columns', "min_wall_columns: a wall's contiguous stretch too short",
        '    if len(run) < options.min_wall_columns'),
    Mutant(
        'foot.bridge', WF, 'bridge_m: gaps of any length along a wall are bridged',
        '    breaks = np.flatnonzero(np.abs(np.diff(along)) > options.bridge_m) + 1',
        '    breaks = np.zeros(0, int)'),
    # -- tracker.py: the confirmation rule
    Mutant(
        'track.confirm_captures', T, 'confirm_captures: published from its first verification',
        'len(track.hits_ns) >= self.options.confirm_captures:', 'len(track.hits_ns) >= 1:'),
    Mutant(
        'track.confirm_window', T, 'confirm_window_s: verifications any time apart confirm',
        '        track.hits_ns = [s for s in track.hits_ns if s >= stamp_ns - window_ns] or'
        ' track.hits_ns[-1:]', '        track.hits_ns = list(track.hits_ns)'),
    Mutant(
        'track.publish_confirmed', T, 'only confirmed tracks are published',
        '            if track.confirmed_ns is None:\n                continue',
        '            if False:\n                continue'),
    Mutant(
        'track.hypotheses_confirm', T,
        'hypotheses neither confirm nor keep a door (they count as verifications)',
        'self._measure(track, predicted[track.track_id], door, stamp_ns, verified=False)',
        'self._measure(track, predicted[track.track_id], door, stamp_ns, verified=True)'),
)
