# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Seeded region growing over superpixels by colour, then the per-pixel colour test inside them."""
from __future__ import annotations

from collections import deque
import math

from guidance_nodes.floor_expansion.colour_model import ColourModel
from guidance_nodes.floor_expansion.expansion_options import GrowingOptions
from guidance_nodes.floor_expansion.superpixels import Superpixels
import numpy as np


def grow_region(starts: np.ndarray, neighbours: np.ndarray, seeds: np.ndarray, allowed: np.ndarray,
                reference_similarity: np.ndarray, roots: np.ndarray, value: np.ndarray,
                value_ok: np.ndarray, options: GrowingOptions, *, similarity_min: float,
                reference_min: float) -> np.ndarray:
    """
    Seeded region growing over superpixels (a BFS over superpixels, not pixels).

    A neighbour joins when allowed (below the horizon) and close to a reference histogram with a
    brightness the seed has; or, less close to the references, very close in colour and
    brightness to the floor superpixel that reaches it (so that a floor darkening slowly into
    a shadow is followed step by step, but a dark bookcase of the floor's hue is not).
    """
    floor = seeds & allowed
    queue = deque(np.flatnonzero(floor).tolist())
    strong = (reference_similarity >= similarity_min) & value_ok
    weak = reference_similarity >= reference_min
    step = math.log(options.neighbour_value_ratio)
    log_value = np.log(np.maximum(value, 1.0))
    while queue:
        i = queue.popleft()
        for j in neighbours[starts[i]:starts[i + 1]]:
            if floor[j] or not allowed[j] or not weak[j]:
                continue
            if strong[j] or (float(roots[i] @ roots[j]) >= options.neighbour_similarity_min
                             and abs(log_value[j] - log_value[i]) <= step):
                floor[j] = True
                queue.append(j)
    return floor


def grow(sp: Superpixels, colour: ColourModel, allowed: np.ndarray, below: np.ndarray,
         options: GrowingOptions) -> tuple[np.ndarray, np.ndarray]:
    """
    (floor superpixels (L,), floor pixels (h, w)).

    Grown from the seed superpixels like a reference, kept to pixels below the horizon and free of
    obstacles (below) whose colour a reference has.
    """
    # A learnt similarity_min above the option raises the neighbours' bar with it.
    reference_min = (
        options.neighbour_reference_min + colour.similarity_min - options.similarity_min
    )
    floor = grow_region(sp.starts, sp.neighbours, colour.start, allowed, colour.similarity,
                        sp.roots, sp.value,
                        colour.value_ok, options, similarity_min=colour.similarity_min,
                        reference_min=reference_min)
    mask = floor[sp.labels] & below
    if options.pixel_support_min > 0:
        # Inside floor superpixels, drop pixels of colours no reference has (their borders).
        mask &= colour.colour_ok
    return floor, mask


__all__ = ['grow', 'grow_region']
