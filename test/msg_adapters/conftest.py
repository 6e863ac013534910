# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Fixtures of the msg_adapters tests: both message-type namespaces and real CDR round trips."""
from __future__ import annotations

from msg_adapters import RCLPY
from msg_adapters import ROSBAGS
import pytest
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message


def wire_roundtrip(msg, types):
    """
    Serialise msg to CDR and read it back with the same library.

    What a subscriber or a bag reader sees.
    """
    if types is RCLPY:
        return deserialize_message(serialize_message(msg), type(msg))
    store = ROSBAGS.typestore
    return store.deserialize_cdr(store.serialize_cdr(msg, msg.__msgtype__), msg.__msgtype__)


def cross_roundtrip(msg, types):
    """
    Serialise msg with one library, deserialise it with the other.

    Live topic -> bag and back.
    """
    if types is RCLPY:
        name = type(msg).__module__.split('.')[0] + '/msg/' + type(msg).__name__
        return ROSBAGS.typestore.deserialize_cdr(serialize_message(msg), name)
    data = bytes(ROSBAGS.typestore.serialize_cdr(msg, msg.__msgtype__))
    return deserialize_message(data, RCLPY.cls(msg.__msgtype__))


@pytest.fixture(params=[RCLPY, ROSBAGS], ids=['rclpy', 'rosbags'])
def types(request):
    return request.param


@pytest.fixture(params=['wire', 'cross'])
def transport(request):
    """How a written message reaches the reader: same-library CDR, or the other library's."""
    return wire_roundtrip if request.param == 'wire' else cross_roundtrip
