# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Option dataclasses: leaves with their paths and metadata, copies with new values, ranges."""
from __future__ import annotations

from dataclasses import dataclass

from guidance_nodes.options import group
from guidance_nodes.options import leaves
from guidance_nodes.options import option
from guidance_nodes.options import out_of_range
from guidance_nodes.options import with_values
import pytest


@dataclass(frozen=True)
class _Inner:
    """The inner group."""

    ratio: float = option(0.5, 'a share', low=0.0, high=1.0)
    span: tuple[float, float] = option((0.4, 1.6), 'a range')


@dataclass(frozen=True)
class _Outer:
    count: int = option(3, 'how many', low=1)
    inner: _Inner = group(_Inner)


def test_leaves_are_named_by_their_path_with_description_and_range():
    found = {leaf.path: leaf for leaf in leaves(_Outer())}
    assert list(found) == ['count', 'inner.ratio', 'inner.span']
    assert (found['inner.ratio'].low, found['inner.ratio'].high) == (0.0, 1.0)
    assert found['count'].description == 'how many' and found['count'].default == 3


def test_with_values_replaces_nested_leaves_and_keeps_the_rest():
    original = _Outer()
    changed = with_values(original, {'inner.ratio': 0.25, 'inner.span': [0.5, 1.5]})
    assert changed.inner.ratio == 0.25 and changed.inner.span == (0.5, 1.5) and changed.count == 3
    assert original.inner.ratio == 0.5            # never modified
    with pytest.raises(KeyError, match='inner.nope'):
        with_values(original, {'inner.nope': 1})


def test_out_of_range_says_which_bound():
    ratio = {leaf.path: leaf for leaf in leaves(_Outer())}['inner.ratio']
    assert out_of_range(ratio, 0.5) == ''
    assert 'at most 1.0' in out_of_range(ratio, 1.5)
    assert 'at least 0.0' in out_of_range(ratio, -0.1)
