# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""UEyeSource: without pyueye / the IDS SDK it says what is missing and how to install it."""
from guidance_nodes.drivers.source import DriverMissing
from guidance_nodes.drivers.ueye_source import missing_parts
from guidance_nodes.drivers.ueye_source import UEyeSource
import pytest


@pytest.mark.skipif(not missing_parts(), reason='pyueye and the IDS SDK are installed here')
def test_missing_sdk_is_named_with_the_fix():
    with pytest.raises(DriverMissing) as err:
        UEyeSource().open()
    message = str(err.value)
    assert message.startswith('uEye camera support needs ')
    for part in missing_parts():
        assert part in message
    if any('pyueye' in part for part in missing_parts()):
        assert 'pip install pyueye' in message
    if any('libueye_api.so' in part for part in missing_parts()):
        assert 'IDS Software Suite' in message and 'ueyeusbdrc' in message
