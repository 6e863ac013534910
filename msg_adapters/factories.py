# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Message classes for writing.

rclpy's generated classes (RCLPY) or rosbags' dataclasses (ROSBAGS).

Both namespaces offer the same small interface, so every adapter writes through it:
``new(msgtype, **fields)`` builds a message (fields left out get their ROS defaults),
``sequence(values, dtype)`` is the container for a variable-length numeric field
(``uint8[]``, ``float32[]``, ...) and ``fixed(values, dtype)`` the one for a fixed-size array
(``float64[9]``). Reading never needs these: the adapters read rclpy and rosbags objects alike
(rclpy gives ``array.array`` / numpy, rosbags numpy; both expose the buffer protocol).
"""
from __future__ import annotations

import array
from functools import lru_cache
import importlib
from typing import Any

import numpy as np

_TYPECODES = {np.dtype(np.uint8): 'B', np.dtype(np.int8): 'b', np.dtype(np.uint16): 'H',
              np.dtype(np.int16): 'h', np.dtype(np.uint32): 'I', np.dtype(np.int32): 'i',
              np.dtype(np.uint64): 'Q', np.dtype(np.int64): 'q', np.dtype(np.float32): 'f',
              np.dtype(np.float64): 'd'}


def _split(msgtype: str) -> tuple[str, str, str]:
    """'sensor_msgs/msg/Image' -> ('sensor_msgs', 'msg', 'Image')."""
    parts = msgtype.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3:
        raise ValueError(f'a message type looks like sensor_msgs/msg/Image, got {msgtype!r}')
    return parts[0], parts[1], parts[2]


class MessageTypes:
    """Interface shared by RCLPY and ROSBAGS; see the module docstring."""

    name = 'abstract'

    def cls(self, msgtype: str) -> type:
        raise NotImplementedError

    def new(self, msgtype: str, **fields: Any) -> Any:
        raise NotImplementedError

    def sequence(self, values: Any, dtype: Any) -> Any:
        raise NotImplementedError

    def fixed(self, values: Any, dtype: Any) -> np.ndarray:
        """Make a fixed-size numeric array field: a numpy array for rclpy and rosbags alike."""
        return np.array(values, dtype=dtype).reshape(-1)

    def __repr__(self) -> str:
        return f'<message types {self.name}>'


class RclpyTypes(MessageTypes):
    """rclpy's generated message classes (imported on first use)."""

    name = 'rclpy'

    def cls(self, msgtype: str) -> type:
        return _rclpy_class(msgtype)

    def new(self, msgtype: str, **fields: Any) -> Any:
        """
        Build a message with these fields, each set through its checked setter.

        Not through the constructor: Jazzy's generated __init__ copies a sequence argument
        (array.array('B', data)), and with field checks off (the default) every setter copies
        again; with check_fields=True a setter stores an array.array as is (no copy at all).
        """
        msg = _checked_instance(self.cls(msgtype))
        for name, value in fields.items():
            setattr(msg, name, value)
        if hasattr(msg, '_check_fields'):
            # Hand the message over with rclpy's default (unchecked) setters, so that callers
            # may assign e.g. numpy scalars as they could to any other message.
            msg._check_fields = False
        return msg

    def sequence(self, values: Any, dtype: Any) -> array.array:
        """
        array.array filled in one memcpy.

        rclpy's setter takes it as is, serialisation memcpys it.

        (A numpy array or memoryview goes through rclpy's per-element check: ~100x slower.)
        """
        arr = np.ascontiguousarray(values, dtype=dtype)
        out = array.array(_TYPECODES[arr.dtype])
        out.frombytes(arr.reshape(-1).view(np.uint8) if arr.size else b'')
        return out


class RosbagsTypes(MessageTypes):
    """rosbags' dataclasses of the ROS 2 Jazzy type store; missing fields get ROS defaults."""

    name = 'rosbags'

    def __init__(self) -> None:
        self._store = None

    @property
    def typestore(self) -> Any:
        """Return the rosbags Typestore (Stores.ROS2_JAZZY), e.g. for serialize_cdr."""
        if self._store is None:
            from rosbags.typesys import get_typestore
            from rosbags.typesys import Stores
            self._store = get_typestore(Stores.ROS2_JAZZY)
        return self._store

    def cls(self, msgtype: str) -> type:
        pkg, kind, name = _split(msgtype)
        return self.typestore.types[f'{pkg}/{kind}/{name}']

    def new(self, msgtype: str, **fields: Any) -> Any:
        pkg, kind, name = _split(msgtype)
        full = f'{pkg}/{kind}/{name}'
        _consts, defs = self.typestore.fielddefs[full]
        unknown = set(fields) - {fname for fname, _ in defs}
        if unknown:
            raise TypeError(f'{full} has no field(s) {", ".join(sorted(unknown))}')
        for fname, desc in defs:
            if fname not in fields:
                fields[fname] = self._default(desc)
        return self.typestore.types[full](**fields)

    def _default(self, desc: tuple) -> Any:
        from rosbags.interfaces import Nodetype
        kind, spec = desc
        if kind == Nodetype.BASE:
            base = spec[0]
            return '' if base in ('string', 'wstring') else (
                False if base == 'bool' else (0.0 if base.startswith('float') else 0))
        if kind == Nodetype.NAME:
            return self.new(spec)
        inner, size = spec
        if inner[0] == Nodetype.BASE and inner[1][0] not in ('string', 'wstring'):
            dtype = np.dtype(_ROSBAGS_NUMPY.get(inner[1][0], inner[1][0]))
            return np.zeros(size if kind == Nodetype.ARRAY else 0, dtype=dtype)
        return [self._default(inner) for _ in range(size if kind == Nodetype.ARRAY else 0)]

    def sequence(self, values: Any, dtype: Any) -> np.ndarray:
        """
        Make a 1-D numpy array; no copy when values already is a contiguous array of that dtype.

        The message then shares memory with values: write it (serialize_cdr) before changing them.
        """
        return np.ascontiguousarray(values, dtype=dtype).reshape(-1)


_ROSBAGS_NUMPY = {'byte': 'uint8', 'char': 'uint8', 'bool': 'bool', 'octet': 'uint8'}


@lru_cache(maxsize=None)
def _rclpy_class(msgtype: str) -> type:
    pkg, kind, name = _split(msgtype)
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


def _checked_instance(cls: type) -> Any:
    """cls(check_fields=True), or cls() for message classes generated before that option."""
    try:
        return cls(check_fields=True)
    except (AssertionError, TypeError):
        return cls()


RCLPY: MessageTypes = RclpyTypes()
ROSBAGS: MessageTypes = RosbagsTypes()
