"""The overlay node's picture size and decoding (pure functions of the node module, no DDS)."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from guidance_nodes.nodes.overlay_node import decode_reduction, picture_bgr, picture_size
from msg_adapters import MessageError, array_to_image, bgr_to_compressed, make_header


def _fisheye(width: int = 1280, height: int = 960) -> np.ndarray:
    """A picture with structure at every scale (gradients and a bright disc)."""
    v, u = np.mgrid[0:height, 0:width]
    image = np.stack([u * 255 // width, v * 255 // height, (u + v) % 256], axis=-1).astype(np.uint8)
    cv2.circle(image, (width // 3, height // 2), height // 5, (255, 255, 255), -1)
    return image


def test_picture_size_and_decode_reduction_follow_the_scale():
    assert picture_size(1280, 960, 0.5) == (640, 480)
    assert picture_size(1280, 960, 1.0) == (1280, 960)
    assert decode_reduction(1280, 960, (640, 480)) == 2
    assert decode_reduction(1280, 960, (1280, 960)) == 1
    assert decode_reduction(1280, 960, (320, 240)) == 4
    assert decode_reduction(1280, 960, (500, 375)) == 2      # never decoded below the picture's size


@pytest.mark.parametrize('scale', [0.5, 0.4, 1.0])
def test_compressed_and_raw_images_come_at_the_picture_size(scale):
    image = _fisheye()
    header = make_header(5, 'fisheye_optical_frame')
    size = picture_size(1280, 960, scale)
    expected = cv2.resize(image, size, interpolation=cv2.INTER_AREA)
    for msg in (bgr_to_compressed(image, header, quality=95), array_to_image(image, 'bgr8', header)):
        out = picture_bgr(msg, size, decode_reduction(1280, 960, size))
        assert (out.shape[1], out.shape[0]) == size and out.dtype == np.uint8
        assert np.abs(out.astype(int) - expected).mean() < 4      # the same picture, JPEG or not


def test_undecodable_data_is_a_message_error():
    msg = bgr_to_compressed(_fisheye(64, 48), make_header(5, 'f'))
    msg.data = b'not a jpeg'
    with pytest.raises(MessageError):
        picture_bgr(msg, (32, 24), 2)
