# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""PointCloud2: xyz and extra fields bit-exact, organised clouds, foreign layouts, malformed."""
from __future__ import annotations

import sys

from msg_adapters import cloud_field
from msg_adapters import cloud_records
from msg_adapters import cloud_to_points
from msg_adapters import make_header
from msg_adapters import MessageError
from msg_adapters import points_to_cloud
import numpy as np
import pytest

RNG = np.random.default_rng(3)


def test_xyz_roundtrip(types, transport):
    points = RNG.normal(size=(1000, 3)).astype(np.float32)
    points[5] = np.nan
    msg = points_to_cloud(points, make_header(42, 'camera_depth_optical_frame', types=types),
                          types=types)
    assert (msg.height, msg.width, msg.point_step, msg.row_step) == (1, 1000, 12, 12000)
    assert [f.name for f in msg.fields] == ['x', 'y', 'z'] and not msg.is_dense
    back = cloud_to_points(transport(msg, types))
    assert back.dtype == np.float32 and back.tobytes() == points.tobytes()


def test_extra_fields(types, transport):
    points = RNG.normal(size=(50, 3)).astype(np.float32)
    fields = {'intensity': RNG.random(50).astype(np.float32),
              'ring': RNG.integers(0, 64, 50).astype(np.uint16),
              'label': RNG.integers(-5, 5, 50).astype(np.int8),
              'normal': RNG.normal(size=(50, 3)),            # float64, count 3
              }
    msg = transport(points_to_cloud(points, make_header(1, 'f', types=types), fields=fields,
                                    types=types), types)
    assert msg.point_step == 12 + 4 + 2 + 1 + 24
    assert cloud_to_points(msg).tobytes() == points.tobytes()
    for name, values in fields.items():
        got = cloud_field(msg, name)
        assert got.dtype == values.dtype and got.tobytes() == values.tobytes(), name


def test_organised(types, transport):
    points = RNG.normal(size=(4, 6, 3)).astype(np.float32)
    msg = transport(points_to_cloud(points, make_header(1, 'f', types=types), types=types), types)
    assert (msg.height, msg.width) == (4, 6)
    assert np.array_equal(cloud_to_points(msg), points.reshape(-1, 3))
    assert cloud_records(msg).shape == (4, 6)


def test_empty(types, transport):
    msg = transport(points_to_cloud(np.zeros((0, 3), np.float32), make_header(1, 'f', types=types),
                                    types=types), types)
    assert cloud_to_points(msg).shape == (0, 3) and msg.is_dense


def foreign_cloud(types, *, big: bool):
    """Return a cloud padded, float64 and reordered as other drivers write it (rows padded too)."""
    height, width, point_step, row_step = 2, 3, 40, 40 * 3 + 8
    order = '>' if big else '<'
    dtype = np.dtype({'names': ['rgb', 'z', 'x', 'y'],
                      'formats': [order + 'u4', order + 'f8', order + 'f8', order + 'f8'],
                      'offsets': [0, 8, 16, 24], 'itemsize': point_step})
    rec = np.zeros((height, width), dtype)
    xyz = RNG.normal(size=(height, width, 3))
    rec['x'], rec['y'], rec['z'] = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    rec['rgb'] = np.arange(6).reshape(2, 3)
    data = np.zeros((height, row_step), np.uint8)
    data[:, :point_step * width] = rec.view(np.uint8).reshape(height, -1)
    fields = [types.new('sensor_msgs/msg/PointField', name=n, offset=o, datatype=d, count=1)
              for n, o, d in (('rgb', 0, 6), ('z', 8, 8), ('x', 16, 8), ('y', 24, 8))]
    msg = types.new('sensor_msgs/msg/PointCloud2', header=make_header(0, 'f', types=types),
                    height=height, width=width, fields=fields, is_bigendian=big,
                    point_step=point_step, row_step=row_step,
                    data=types.sequence(data.reshape(-1), np.uint8), is_dense=True)
    return msg, xyz.reshape(-1, 3).astype(np.float32)


@pytest.mark.parametrize('big', [False, True])
def test_foreign_layout(types, transport, big):
    msg, xyz = foreign_cloud(types, big=big)
    msg = transport(msg, types)
    assert np.array_equal(cloud_to_points(msg), xyz)
    assert cloud_field(msg, 'rgb').tolist() == list(range(6))


def test_malformed(types):
    msg = points_to_cloud(RNG.normal(size=(10, 3)).astype(np.float32),
                          make_header(0, 'f', types=types),
                          types=types)
    msg.data = types.sequence(np.zeros(119, np.uint8), np.uint8)
    with pytest.raises(MessageError,
                       match=r'data has 119 bytes, expected row_step x height = 120 x 1'):
        cloud_to_points(msg)
    nox = points_to_cloud(RNG.normal(size=(10, 3)).astype(np.float32),
                          make_header(0, 'f', types=types),
                          types=types)
    nox.fields[0].name = 'a'
    with pytest.raises(MessageError, match=r"no field 'x' \(fields: a, y, z\)"):
        cloud_to_points(nox)
    bad = points_to_cloud(RNG.normal(size=(10, 3)).astype(np.float32),
                          make_header(0, 'f', types=types),
                          types=types)
    bad.fields[2].offset = 10
    with pytest.raises(MessageError, match=r"field 'z' .* runs past point_step"):
        cloud_to_points(bad)
    bad.fields[2].offset, bad.fields[2].datatype = 8, 42
    with pytest.raises(MessageError, match='unknown datatype 42'):
        cloud_to_points(bad)
    bad.fields[2].datatype, bad.row_step = 7, 100
    with pytest.raises(MessageError, match='row_step 100 is smaller'):
        cloud_to_points(bad)


def test_bad_arrays(types):
    header = make_header(0, 'f', types=types)
    with pytest.raises(MessageError, match=r'shape \(N, 3\)'):
        points_to_cloud(np.zeros((5, 2)), header, types=types)
    with pytest.raises(MessageError, match="field 'i' has shape"):
        points_to_cloud(np.zeros((5, 3)), header, fields={'i': np.zeros(4)}, types=types)
    with pytest.raises(MessageError, match='clashes'):
        points_to_cloud(np.zeros((5, 3)), header, fields={'x': np.zeros(5)}, types=types)


def test_native_byte_order_written(types):
    msg = points_to_cloud(np.zeros((1, 3)), make_header(0, 'f', types=types), types=types)
    assert bool(msg.is_bigendian) == (sys.byteorder == 'big')
