# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
sensor_msgs/PointCloud2 <-> (N, 3) float32 points and named per-point fields.

Written clouds are packed (no padding), unorganised (height 1) for (N, 3) points or organised
for (H, W, 3). Reading handles any field layout, padding in point_step and row_step, either
byte order, and float64 coordinates (converted to float32).
"""
from __future__ import annotations

import sys
from typing import Any

from msg_adapters._buffers import as_bytes
from msg_adapters.errors import MessageError
from msg_adapters.factories import MessageTypes
from msg_adapters.factories import RCLPY
import numpy as np

# sensor_msgs/PointField datatypes
INT8, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 = range(1, 9)
_DATATYPES = {INT8: np.int8, UINT8: np.uint8, INT16: np.int16, UINT16: np.uint16,
              INT32: np.int32, UINT32: np.uint32, FLOAT32: np.float32, FLOAT64: np.float64}
_CODES = {np.dtype(v): k for k, v in _DATATYPES.items()}
_XYZ = ('x', 'y', 'z')


def _field_arrays(fields: dict[str, np.ndarray] | None,
                  lead: tuple[int, ...]) -> list[tuple[str, np.ndarray]]:
    out = []
    for name, values in (fields or {}).items():
        arr = np.asarray(values)
        if name in _XYZ:
            raise MessageError(f'extra field {name!r} clashes with the x/y/z coordinates')
        if arr.dtype.newbyteorder('=') not in _CODES:
            raise MessageError(f'field {name!r} has dtype {arr.dtype.name}; PointCloud2 supports '
                               f'{", ".join(d.name for d in _CODES)}')
        if arr.shape[:len(lead)] != lead or arr.ndim > len(lead) + 1:
            raise MessageError(f'field {name!r} has shape {arr.shape}, expected {lead} or '
                               f'{lead + ("count",)} to match the points')
        out.append((name, arr.astype(arr.dtype.newbyteorder('='), copy=False)))
    return out


def points_to_cloud(points: np.ndarray, header: Any, *, fields: dict[str, np.ndarray]
                    | None = None,
                    types: MessageTypes = RCLPY) -> Any:
    """PointCloud2 of (N, 3) points (or organised (H, W, 3)), x y z float32 plus extra fields."""
    pts = np.asarray(points)
    if pts.ndim not in (2, 3) or pts.shape[-1] != 3:
        raise MessageError(f'points must have shape (N, 3) or (H, W, 3), got {pts.shape}')
    lead = pts.shape[:-1]
    height, width = (1, lead[0]) if pts.ndim == 2 else lead
    extras = _field_arrays(fields, lead)
    names, formats, counts = list(_XYZ), [np.float32] * 3, [1, 1, 1]
    for name, arr in extras:
        count = 1 if arr.ndim == len(lead) else arr.shape[-1]
        names.append(name)
        formats.append((arr.dtype, (count,)) if count != 1 else arr.dtype)
        counts.append(count)
    dtype = np.dtype({'names': names, 'formats': formats})   # packed, native byte order
    if not extras:
        packed = np.ascontiguousarray(pts, dtype=np.float32)   # already the packed layout
    else:
        packed = np.empty(lead, dtype=dtype)
        for i, name in enumerate(_XYZ):
            packed[name] = pts[..., i]
        for name, arr in extras:
            packed[name] = arr
    point_fields = [types.new('sensor_msgs/msg/PointField', name=name,
                              offset=dtype.fields[name][1],
                              datatype=_CODES[dtype.fields[name][0].base.newbyteorder('=')],
                              count=count)
                    for name, count in zip(names, counts)]
    is_dense = bool(np.isfinite(pts).all())
    return types.new('sensor_msgs/msg/PointCloud2', header=header, height=height, width=width,
                     fields=point_fields, is_bigendian=sys.byteorder == 'big',
                     point_step=dtype.itemsize, row_step=dtype.itemsize * width,
                     data=types.sequence(packed.reshape(-1).view(np.uint8), np.uint8),
                     is_dense=is_dense)


def _describe(msg: Any) -> str:
    return f'point cloud {msg.width}x{msg.height}, point_step {msg.point_step}'


def _record_dtype(msg: Any) -> np.dtype:
    """Structured dtype of one point, byte order of the message, itemsize point_step."""
    order = '>' if msg.is_bigendian else '<'
    names, formats, offsets = [], [], []
    point_step = int(msg.point_step)
    for field in msg.fields:
        base = _DATATYPES.get(int(field.datatype))
        if base is None:
            raise MessageError(f'{_describe(msg)}: field {field.name!r} has unknown datatype '
                               f'{field.datatype}')
        count = max(int(field.count), 1)
        fdtype = np.dtype(base).newbyteorder(order)
        end = int(field.offset) + fdtype.itemsize * count
        if end > point_step:
            raise MessageError(f'{_describe(msg)}: field {field.name!r} (offset {field.offset}, '
                               f'{count} x {fdtype.itemsize} bytes) runs past point_step')
        if field.name in names:
            raise MessageError(f'{_describe(msg)}: field {field.name!r} appears twice')
        names.append(field.name)
        formats.append((fdtype, (count,)) if count != 1 else fdtype)
        offsets.append(int(field.offset))
    try:
        return np.dtype({'names': names, 'formats': formats, 'offsets': offsets,
                         'itemsize': point_step})
    except ValueError as err:
        raise MessageError(f'{_describe(msg)}: fields overlap or do not fit ({err})') from None


def cloud_records(msg: Any) -> np.ndarray:
    """Read-only structured (H, W) view of a PointCloud2's points (no copy)."""
    height, width = int(msg.height), int(msg.width)
    point_step, row_step = int(msg.point_step), int(msg.row_step)
    dtype = _record_dtype(msg)
    if row_step < point_step * width:
        raise MessageError(f'{_describe(msg)}: row_step {row_step} is smaller than '
                           f'width x point_step = {point_step * width}')
    data = as_bytes(msg.data)
    if data.size != row_step * height:
        raise MessageError(f'{_describe(msg)}: data has {data.size} bytes, expected '
                           f'row_step x height = {row_step} x {height} = {row_step * height}')
    if data.size == 0 or width == 0:
        return np.zeros((height, width), dtype=dtype)
    view = np.ndarray((height, width), dtype=dtype, buffer=data, strides=(row_step, point_step))
    view.flags.writeable = False
    return view


def _column(records: np.ndarray, name: str, msg: Any) -> np.ndarray:
    if name not in (records.dtype.names or ()):
        raise MessageError(f'{_describe(msg)} has no field {name!r} '
                           f'(fields: {", ".join(records.dtype.names or ()) or "none"})')
    return records[name]


def cloud_to_points(msg: Any) -> np.ndarray:
    """float32 (N, 3) x y z of a PointCloud2; organised clouds flattened row-major, NaN kept."""
    records = cloud_records(msg)
    points = np.empty((records.size, 3), dtype=np.float32)
    for i, name in enumerate(_XYZ):
        column = _column(records, name, msg)
        if column.ndim != 2:
            raise MessageError(f'{_describe(msg)}: field {name!r} must have count 1')
        points[:, i] = column.reshape(-1)
    return points


def cloud_field(msg: Any, name: str) -> np.ndarray:
    """(N,) or (N, count) native-order copy of one named field, N = width x height."""
    records = cloud_records(msg)
    column = _column(records, name, msg)
    base = column.dtype.newbyteorder('=')
    return np.array(column, dtype=base).reshape((records.size,) + column.shape[2:])
