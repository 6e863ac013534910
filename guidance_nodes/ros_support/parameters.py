"""Node parameters declared once from a tuple of ParamSpec, overridable from config/<node>.yaml.

The type of each parameter is that of its default. An integer given for a float parameter (a
YAML `range_max: 20`) is accepted and converted; any other type is refused with a GuidanceError
naming the parameter, the expected type and the value (at start-up, so the node exits with one
clear line), and later `ros2 param set` calls of the wrong type are rejected.
"""
from __future__ import annotations

import types as pytypes
from dataclasses import dataclass
from typing import Any, Iterable

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from guidance_nodes.errors import GuidanceError


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: name, default (which fixes its type), description, read_only."""

    name: str
    default: Any
    description: str
    read_only: bool = False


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
    """value converted to the type of spec.default, or GuidanceError."""
    cls, is_list = _kind(spec.default)
    try:
        if is_list:
            if not isinstance(value, (list, tuple)) or isinstance(value, str):
                raise TypeError
            return [_coerce_scalar(v, cls) for v in value]
        return _coerce_scalar(value, cls)
    except TypeError:
        raise GuidanceError(f'parameter {spec.name} must be {_describe(cls, is_list)}, '
                            f'got {value!r}') from None


def attribute_name(name: str) -> str:
    """Attribute of the namespace for a parameter name ('grid.resolution_m' -> 'grid_resolution_m')."""
    return name.replace('.', '_')


def declare_parameters(node: Node, specs: Iterable[ParamSpec]) -> pytypes.SimpleNamespace:
    """Declare every spec on node (with its description) and return the current values."""
    specs = tuple(specs)
    values = {}
    for spec in specs:
        _kind(spec.default)   # fail early on an untyped default
        descriptor = ParameterDescriptor(description=spec.description, read_only=spec.read_only,
                                         dynamic_typing=True)
        declared = node.declare_parameter(spec.name, spec.default, descriptor).value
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
