# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Procedural textures.

The chequered floor alternates its two colours and fades to their mean far away.
"""
from __future__ import annotations

from guidance_nodes.sim import palette as P
from guidance_nodes.sim.textures import albedo
import numpy as np


def test_checker_alternates_its_colours_cell_by_cell():
    m = P.CHECKER_TILES
    s = m.scale_m
    centres = np.array([[0.0, 0.0], [s, 0.0], [0.0, s], [s, s], [2 * s, 0.0]])
    colour = albedo(m, centres, np.full(len(centres), 0.002))
    light = colour.sum(axis=1) > 0.5 * (np.sum(m.colour_bgr) + np.sum(m.second_bgr))
    assert light.tolist() == [True, False, False, True, True]
    np.testing.assert_allclose(colour[light].mean(axis=0), m.colour_bgr, rtol=0.15)
    np.testing.assert_allclose(colour[~light].mean(axis=0), m.second_bgr, rtol=0.25)


def test_checker_seen_from_far_is_the_mean_of_its_colours():
    m = P.CHECKER_TILES
    uv = np.random.default_rng(0).uniform(0, 10, (2000, 2))
    far = albedo(m, uv, np.full(len(uv), 4 * m.scale_m))
    mean = 0.5 * (np.asarray(m.colour_bgr) + np.asarray(m.second_bgr))
    np.testing.assert_allclose(far.mean(axis=0), mean, rtol=0.05)
    assert far.std(axis=0).max() < 0.05
