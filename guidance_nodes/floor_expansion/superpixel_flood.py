# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
The floor and what is surely not floor compete for every superpixel.

A watershed on the superpixel graph.

Toward the rim of a fisheye the floor darkens (lens vignetting, the lights' falloff) and looks
less like the seed, and more like the dim lower walls, than its own neighbours do: compared with
the seed alone it is lost along superpixel borders. Compared with its neighbours it changes
gradually, while where it meets a wall or an obstacle the appearance steps. So both sides flood
the adjacency graph at once, each superpixel going to the side that reaches it by the smaller
largest step (a minimax path: the watershed cut of the superpixel graph). The floor's side starts
from the seed and from grown floor that looks unlike the walls, and takes only gradual steps
(a step no larger than `flood.similarity_step` / `flood.value_step`); the other side starts from
what is surely no floor (above the horizon, seen obstacles, the wearer) and takes any step, so
that where the floor meets something that looks alike, the larger step between them decides.
Superpixel means average out texture and noise, which a pixel watershed over a long way from its
markers does not: there, the nearer marker wins a plateau.
"""
from __future__ import annotations

from dataclasses import dataclass
import heapq
import math

from guidance_nodes.floor_expansion.expansion_options import FloodOptions
from guidance_nodes.floor_expansion.superpixels import Superpixels
import numpy as np

# A superpixel is surely not floor when this share of its pixels is (above the horizon, obstacles,
# the wearer).
SURELY_NOT_SHARE = 0.95
# The brightness fall-off is fitted to at least this many floor superpixels, twice (the second time
# without those more than this many robust spreads off the first fit), and darkens at most e^-1.
FALLOFF_MIN_SUPERPIXELS = 12
FALLOFF_INLIER_SPREADS = 2.5
FALLOFF_MAX_LOG = -1.0


@dataclass(frozen=True, eq=False)
class Claims:
    """Which side of the superpixel flood took each superpixel, and by how clear a margin."""

    # (L,) the largest step on the floor's best way to it (inf: out of its reach)
    floor_step: np.ndarray
    other_step: np.ndarray      # (L,) ... on the other side's best way

    @property
    def floor(self) -> np.ndarray:
        """(L,) superpixels the floor reaches by a smaller largest step than the other side."""
        return np.isfinite(self.floor_step) & (self.floor_step < self.other_step)

    @property
    def not_floor(self) -> np.ndarray:
        return ~self.floor & np.isfinite(self.other_step)

    def margin(self) -> np.ndarray:
        """(L,) how much smaller the floor's largest step is than the other's (< 0: it wins)."""
        with np.errstate(invalid='ignore'):
            return np.nan_to_num(self.other_step - self.floor_step, nan=0.0, posinf=np.inf,
                                 neginf=-np.inf)


def falloff_log_gain(off_axis2: np.ndarray, log_value: np.ndarray, area: np.ndarray,
                     floor: np.ndarray) -> np.ndarray:
    """
    Return (L,) the log of the floor's brightness fall-off at each superpixel.

    It is taken at the superpixel's squared angle off the axis.

    Lens vignetting and the lights' falloff dim the floor smoothly toward the rim: log V = a + b t
    in t = theta^2, fitted to the grown floor's superpixels (area-weighted, once more without those
    far off the first fit: shadows, sunlit patches). Only darkening counts (b <= 0), at most
    FALLOFF_MAX_LOG; without enough floor, none. Straight in t, it extrapolates to the rim gently
    (a lens darkens faster there: the fall-off is underestimated rather than invented).
    """
    keep = floor.copy()
    coef = np.zeros(2)
    for _ in range(2):
        if np.count_nonzero(keep) < FALLOFF_MIN_SUPERPIXELS:
            return np.zeros(len(log_value))
        design = np.stack([np.ones(np.count_nonzero(keep)), off_axis2[keep]], axis=1)
        w = np.sqrt(area[keep])
        coef = np.linalg.lstsq(design * w[:, None], log_value[keep] * w, rcond=None)[0]
        residual = np.abs(log_value - (coef[0] + coef[1] * off_axis2))
        spread = 1.4826 * np.median(residual[keep]) + 1e-3
        keep = floor & (residual <= FALLOFF_INLIER_SPREADS * spread)
    return np.maximum(min(coef[1], 0.0) * off_axis2, FALLOFF_MAX_LOG)


def step_sizes(sp: Superpixels, options: FloodOptions, log_gain: np.ndarray
               | None = None) -> np.ndarray:
    """
    Return the appearance step across every adjacency edge, in units of the gradual step.

    In CSR order of sp.neighbours: the larger of the histogram unlikeness and the brightness ratio,
    each over its limit. log_gain: the floor's brightness fall-off (falloff_log_gain), taken out of
    the brightness first.
    """
    src = np.repeat(np.arange(sp.count), np.diff(sp.starts))
    dst = sp.neighbours
    likeness = np.einsum('ij,ij->i', sp.roots[src], sp.roots[dst])
    unlike = (1.0 - likeness) / max(1.0 - options.similarity_step, 1e-6)
    log_value = np.log(np.maximum(sp.value, 1.0))
    if log_gain is not None:
        log_value = log_value - log_gain
    brighter = np.abs(log_value[src] - log_value[dst]) / math.log(max(options.value_step, 1.0
                                                                      + 1e-6))
    return np.maximum(unlike, brighter).astype(np.float64)


def minimax_steps(starts: np.ndarray, neighbours: np.ndarray, steps: np.ndarray,
                  markers: np.ndarray,
                  may_enter: np.ndarray, max_step: float = math.inf) -> np.ndarray:
    """
    Return (L,) the smallest largest step on a way from a marker to each superpixel.

    In Prim's order (a flood by the lowest level first), entering only may_enter superpixels by
    steps up to max_step (inf: not reached).
    """
    n = len(starts) - 1
    best = np.full(n, np.inf)
    done = np.zeros(n, bool)
    heap = [(0.0, int(i)) for i in np.flatnonzero(markers)]
    heapq.heapify(heap)
    starts_l, neighbours_l, steps_l, enter = (
        starts.tolist(), neighbours.tolist(), steps.tolist(), may_enter.tolist(),)
    while heap:
        key, i = heapq.heappop(heap)
        if done[i]:
            continue
        done[i], best[i] = True, key
        for e in range(starts_l[i], starts_l[i + 1]):
            j = neighbours_l[e]
            s = steps_l[e]
            if done[j] or s > max_step or not enter[j]:
                continue
            heapq.heappush(heap, (max(key, s), j))
    return best


def superpixel_claims(sp: Superpixels, *, start: np.ndarray, sure_floor: np.ndarray,
                      grown: np.ndarray,
                      surely_not: np.ndarray, allowed: np.ndarray,
                      options: FloodOptions) -> Claims:
    """
    Run the flood of one frame.

    The floor from the seed (start) and sure floor, into allowed superpixels by gradual steps; the
    other side from the superpixels mostly on surely_not pixels, anywhere. grown: the floor region
    growing took (the brightness fall-off is fitted to it).
    """
    log_gain = None
    if options.falloff:
        log_gain = falloff_log_gain(sp.off_axis2, np.log(np.maximum(sp.value, 1.0)), sp.area,
                                    grown)
    steps = step_sizes(sp, options, log_gain)
    not_markers = sp.share(surely_not) >= SURELY_NOT_SHARE
    floor_markers = (start | sure_floor) & ~not_markers
    everywhere = np.ones(sp.count, bool)
    return Claims(floor_step=minimax_steps(sp.starts, sp.neighbours, steps, floor_markers, allowed,
                                           options.max_floor_step),
                  other_step=minimax_steps(sp.starts, sp.neighbours, steps, not_markers,
                                           everywhere))


__all__ = ['Claims', 'falloff_log_gain', 'minimax_steps', 'step_sizes', 'superpixel_claims']
