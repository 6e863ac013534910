# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Options of an algorithm as frozen dataclasses.

The one source of defaults, descriptions and ranges.

    @dataclass(frozen=True)
    class GrowingOptions:
        similarity_min: float = option(0.70, 'Bhattacharyya coefficient to a reference, at least',
                                       low=0.0, high=1.0)

    @dataclass(frozen=True)
    class ExpansionOptions:
        growing: GrowingOptions = group(GrowingOptions)

A node declares one ROS parameter per leaf field, named by its path (`growing.similarity_min`),
with the description and range given here (ros_support.parameters.option_specs); config/*.yaml
holds only values that differ from these defaults. No rclpy here: the algorithms import it.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Iterator

DESCRIPTION = 'description'
LOW = 'low'
HIGH = 'high'
READ_ONLY = 'read_only'


def option(default: Any, description: str, *, low: float | None = None, high: float | None = None,
           read_only: bool = False) -> Any:
    """Make a dataclass field with its description and, for numbers, the range [low, high]."""
    return dataclasses.field(default=default, metadata={DESCRIPTION: description, LOW: low,
                                                        HIGH: high,
                                                        READ_ONLY: read_only})


def group(cls: type) -> Any:
    """Make a dataclass field holding a nested group of options (its own defaults)."""
    return dataclasses.field(default_factory=cls,
                             metadata={DESCRIPTION: (cls.__doc__ or '').strip()})


@dataclass(frozen=True)
class Leaf:
    """One leaf option: its dotted path, default value and metadata."""

    path: str
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    read_only: bool = False


def leaves(options: Any, prefix: str = '') -> Iterator[Leaf]:
    """Every leaf option of a (nested) options dataclass instance, depth first in field order."""
    for f in dataclasses.fields(options):
        value = getattr(options, f.name)
        path = f'{prefix}{f.name}'
        if dataclasses.is_dataclass(value):
            yield from leaves(value, prefix=f'{path}.')
        else:
            meta = f.metadata
            yield Leaf(path=path, default=value, description=meta.get(DESCRIPTION, ''),
                       low=meta.get(LOW), high=meta.get(HIGH),
                       read_only=bool(meta.get(READ_ONLY, False)))


def with_values(options: Any, values: dict[str, Any]) -> Any:
    """
    Return a copy of options with leaves replaced by dotted path.

    {'growing.similarity_min': 0.7}; lists become tuples where the default is a tuple. KeyError
    for a path that is no leaf.
    """
    known = {leaf.path: leaf for leaf in leaves(options)}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise KeyError(f'no such option: {", ".join(unknown)}')
    nested: dict[str, dict[str, Any]] = {}
    direct: dict[str, Any] = {}
    for path, value in values.items():
        if isinstance(known[path].default, tuple) and isinstance(value, list):
            value = tuple(value)
        head, dot, rest = path.partition('.')
        if dot:
            nested.setdefault(head, {})[rest] = value
        else:
            direct[head] = value
    for head, inner in nested.items():
        direct[head] = with_values(getattr(options, head), inner)
    return dataclasses.replace(options, **direct)


def out_of_range(leaf: Leaf, value: Any) -> str:
    """Why value is outside the leaf's range ('' when it is inside or the leaf has none)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return ''
    if leaf.low is not None and value < leaf.low:
        return f'{leaf.path} must be at least {leaf.low}, got {value}'
    if leaf.high is not None and value > leaf.high:
        return f'{leaf.path} must be at most {leaf.high}, got {value}'
    return ''


__all__ = ['Leaf', 'group', 'leaves', 'option', 'out_of_range', 'with_values']
