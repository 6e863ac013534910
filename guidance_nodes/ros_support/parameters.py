# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Node parameters declared once, overridable from config/<node>.yaml.

From ParamSpecs (node wiring: rig_file, tolerances) or from an algorithm's options dataclass
(guidance_nodes.options), whose fields give every parameter its default, description and range.

The type of each parameter is that of its default. An integer given for a float parameter (a
YAML `range_max: 20`) is accepted and converted; any other type is refused with a GuidanceError
naming the parameter, the expected type and the value (at start-up, so the node exits with one
clear line), and later `ros2 param set` calls of the wrong type are rejected.
"""
from __future__ import annotations

import array
from dataclasses import dataclass
import types as pytypes
from typing import Any, Callable, Iterable

from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import Leaf
from guidance_nodes.options import leaves
from guidance_nodes.options import out_of_range
from guidance_nodes.options import with_values
from rcl_interfaces.msg import FloatingPointRange
from rcl_interfaces.msg import IntegerRange
from rcl_interfaces.msg import ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import InvalidParameterValueException
from rclpy.node import Node
from rclpy.parameter import Parameter


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: name, default (which fixes its type), description, read_only, range."""

    name: str
    default: Any
    description: str
    read_only: bool = False
    low: float | None = None      # the allowed range of a number, when it has one
    high: float | None = None

    def leaf(self) -> Leaf:
        return Leaf(path=self.name, default=self.default, description=self.description,
                    low=self.low,
                    high=self.high, read_only=self.read_only)


# Node wiring shared by several nodes; read-only: the node is built with them.
RIG_FILE = ParamSpec('rig_file', '',
                     'the rig file (rig.yaml: cameras, extrinsics; empty: config/rig.yaml)',
                     read_only=True)
PAIR_TOLERANCE = ParamSpec('pair_tolerance_s', 0.04,
                           'inputs pair with a capture stamped within this (s)',
                           read_only=True, low=0.0, high=1.0)
# The critical path's entry nodes (floor_plane, floor_expansion) thin a stream that comes faster
# than this (a flood: a driver gone wrong, a hostile publisher) by stamps, the same frames in both
# nodes, so the depth and fisheye halves of a capture go on together
# (flood_throttle.FloodThrottle).
CAPTURE_MAX_RATE = ParamSpec(
    'max_rate_hz', 40.0, 'a stream faster than this (frames per second of stamp time) '
    'is thinned to it; skipped frames are counted as skipped_over_rate (0: never)', read_only=True,
    low=0.0, high=10000.0)


_SCALARS = ((bool, 'a boolean'), (int, 'an integer'), (float, 'a number'), (str, 'a string'))


def _kind(value: Any) -> tuple[type, bool]:
    """(element type, is_list) of a parameter value."""
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError('an empty list default has no element type; give a typed default')
        return _kind(value[0])[0], True
    for cls, _ in _SCALARS:
        if type(value) is cls:   # bool is an int subclass: match exactly
            return cls, False
    raise ValueError(f'unsupported parameter default {value!r}')


def _describe(cls: type, is_list: bool) -> str:
    name = dict(_SCALARS)[cls]
    return f'a list of {name.split(" ", 1)[1]}s' if is_list else name


def _coerce_scalar(value: Any, cls: type) -> Any:
    if type(value) is cls:
        return value
    if cls is float and type(value) is int:
        return float(value)
    raise TypeError


def coerce(spec: ParamSpec, value: Any) -> Any:
    """Convert value to the type of spec.default and inside its range, or GuidanceError."""
    cls, is_list = _kind(spec.default)
    try:
        if is_list:
            # the parameter service gives array.array
            if not isinstance(value, (list, tuple, array.array)):
                raise TypeError
            converted = [_coerce_scalar(v, cls) for v in value]
        else:
            converted = _coerce_scalar(value, cls)
    except TypeError:
        raise GuidanceError(f'parameter {spec.name} must be {_describe(cls, is_list)}, '
                            f'got {value!r}') from None
    for item in (converted if is_list else [converted]):
        problem = out_of_range(spec.leaf(), item)
        if problem:
            raise GuidanceError(f'parameter {problem}')
    return converted


def _range(spec: ParamSpec) -> dict[str, list]:
    """Return the descriptor's range of a number parameter (so `ros2 param describe` shows it)."""
    if spec.low is None and spec.high is None:
        return {}
    cls, _is_list = _kind(spec.default)
    if cls is float:
        return {'floating_point_range': [FloatingPointRange(
            from_value=float(spec.low if spec.low is not None else -1e300),
            to_value=float(spec.high if spec.high is not None else 1e300), step=0.0)]}
    if cls is int:
        return {'integer_range': [IntegerRange(
            from_value=int(spec.low if spec.low is not None else -2 ** 63),
            to_value=int(spec.high if spec.high is not None else 2 ** 63 - 1), step=1)]}
    return {}


def attribute_name(name: str) -> str:
    """
    Return the namespace's attribute for a parameter name.

    'grid.resolution_m' -> 'grid_resolution_m'.
    """
    return name.replace('.', '_')


def declare_parameters(node: Node, specs: Iterable[ParamSpec]) -> pytypes.SimpleNamespace:
    """Declare every spec on node (with its description) and return the current values."""
    specs = tuple(specs)
    values = {}
    for spec in specs:
        _kind(spec.default)   # fail early on an untyped default
        descriptor = ParameterDescriptor(description=spec.description, read_only=spec.read_only,
                                         dynamic_typing=True, **_range(spec))
        try:
            declared = node.declare_parameter(spec.name, spec.default, descriptor).value
        except InvalidParameterValueException as err:   # rcl checked the descriptor's range first
            raise GuidanceError(
                f'parameter {spec.name} must lie in [{spec.low}, {spec.high}]: {err}'
            ) from None
        value = coerce(spec, declared)
        if value != declared or type(value) is not type(declared):
            # Keep the node's parameter of the declared type (e.g. 20 -> 20.0).
            node.set_parameters([Parameter(spec.name, value=value)])
        values[attribute_name(spec.name)] = value
    by_name = {spec.name: spec for spec in specs}

    def _check(params: list[Parameter]) -> SetParametersResult:
        for param in params:
            spec = by_name.get(param.name)
            if spec is None:
                continue
            try:
                coerce(spec, param.value)
            except GuidanceError as err:
                return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(_check)
    return pytypes.SimpleNamespace(**values)


def option_specs(options: Any, *, prefix: str = '', read_only: bool = False,
                 exclude: Iterable[str] = ()) -> tuple[ParamSpec, ...]:
    """
    Return one ParamSpec per leaf of an options dataclass instance (tuples become lists).

    Named prefix + path; leaves whose path is in exclude (values a node takes from elsewhere, e.g.
    the rig) are not.
    """
    skipped = set(exclude)
    return tuple(ParamSpec(f'{prefix}{leaf.path}', list(leaf.default)
                           if isinstance(leaf.default, tuple)
                           else leaf.default, leaf.description, read_only=read_only
                           or leaf.read_only,
                           low=leaf.low, high=leaf.high)
                 for leaf in leaves(options) if leaf.path not in skipped)


def declare_options(node: Node, options: Any, *, prefix: str = '',
                    on_change: Callable[[Any], None] | None = None,
                    exclude: Iterable[str] = ()) -> Any:
    """
    Declare an options dataclass as parameters; return the options with the node's values.

    A later `ros2 param set` of one of them is checked (type, range, and the options' own checks:
    the new options are built, so a dataclass __post_init__ may refuse the combination) and, when
    on_change is given, applied: on_change gets the new options after the change. Without
    on_change the parameters are read-only, so a change cannot be accepted and then ignored.
    Leaves named in exclude are not declared and keep the value they have in `options`.
    """
    specs = option_specs(options, prefix=prefix, read_only=on_change is None, exclude=exclude)
    values = declare_parameters(node, specs)
    by_name = {spec.name: spec for spec in specs}
    paths = {spec.name: spec.name[len(prefix):] for spec in specs}
    try:
        current = [with_values(options, {paths[s.name]: getattr(values, attribute_name(s.name))
                                         for s in specs})]
    except (GuidanceError, ValueError) as err:   # the options' own checks refused the combination
        raise GuidanceError(f'parameters of {type(options).__name__}: {err}') from None
    if on_change is None:
        return current[0]

    def _changed(params: list[Parameter]) -> dict[str, Any]:
        return {paths[p.name]: coerce(by_name[p.name], p.value) for p in params if p.name in paths}

    def _check(params: list[Parameter]) -> SetParametersResult:
        try:
            with_values(current[0], _changed(params))
        except (GuidanceError, ValueError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _applied(params: list[Parameter]) -> None:
        changed = _changed(params)
        if changed:
            current[0] = with_values(current[0], changed)
            on_change(current[0])

    node.add_on_set_parameters_callback(_check)
    node.add_post_set_parameters_callback(_applied)
    return current[0]
