# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Stage 2's options: every one described, defaults inside their ranges."""
from __future__ import annotations

import dataclasses

from guidance_nodes.floor_expansion.expansion_options import ExpansionOptions
from guidance_nodes.options import leaves
from guidance_nodes.options import out_of_range


def test_every_option_is_described_and_its_default_lies_in_its_range():
    found = list(leaves(ExpansionOptions()))
    assert len(found) >= 61
    for leaf in found:
        assert leaf.description, f'{leaf.path} has no description'
        for value in (leaf.default if isinstance(leaf.default, tuple) else (leaf.default,)):
            assert not out_of_range(leaf, value), out_of_range(leaf, value)
    # every group too
    assert all(f.metadata['description'] for f in dataclasses.fields(ExpansionOptions))
