# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
OpenNISource on the real libOpenNI2 (Debian's libopenni2-0) through the primesense bindings.

No Xtion is plugged in here, so the tests check the library loads and says so clearly, and read
real frames from OpenNI2's own software device (URI 'Dummy', the DummyDevice driver shipped
with the library: 320x240 depth in 1 mm units at 30 fps). Each runs in a fresh process, as
OpenNI2 is initialised once per process and shut down at its exit.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
import subprocess
import sys
import textwrap

from guidance_nodes.drivers.openni_source import library_dirs
from guidance_nodes.drivers.openni_source import LIBRARY_NAME
import pytest


def _run(code: str, env: dict | None = None) -> dict:
    result = subprocess.run([sys.executable, '-c', textwrap.dedent(code)], capture_output=True,
                            text=True,
                            timeout=60, env={**os.environ, **(env or {})})
    assert result.returncode == 0, f'exit {result.returncode}: {result.stdout}{result.stderr}'
    return json.loads(result.stdout.strip().splitlines()[-1])


def _openni_available() -> bool:
    return any((Path(d) / LIBRARY_NAME).is_file() for d in library_dirs())


needs_openni = pytest.mark.skipif(not _openni_available(),
                                  reason=f'{LIBRARY_NAME} is not installed')


@needs_openni
def test_library_loads_and_reports_no_device():
    got = _run("""
        import json
        from guidance_nodes.drivers.openni_source import OpenNISource, initialize
        from guidance_nodes.drivers.source import SourceUnavailable
        folder = initialize()
        try:
            OpenNISource().open()
            message = None
        except SourceUnavailable as err:
            message = str(err)
        print(json.dumps(dict(folder=folder, message=message)))
    """)
    assert (Path(got['folder']) / LIBRARY_NAME).is_file()
    assert (
        got['message'] == 'no OpenNI2 device found (is the Xtion plugged in? lsusb should list '
        '1d27:0600 or 1d27:0601; use uri:=FILE.oni to replay a recording)')


@needs_openni
def test_unknown_uri_and_missing_recording_are_named():
    got = _run("""
        import json
        from guidance_nodes.drivers.openni_source import OpenNISource
        from guidance_nodes.drivers.source import SourceUnavailable
        out = {}
        for uri in ('1d27/0601@3/7', '/nonexistent/walk.oni'):
            try:
                OpenNISource(uri=uri).open()
            except SourceUnavailable as err:
                out[uri] = str(err)
        print(json.dumps(out))
    """)
    assert got['1d27/0601@3/7'].startswith(
        "cannot open OpenNI2 device 1d27/0601@3/7: DeviceOpen: Couldn't open"
    )
    assert 'is the Xtion plugged in?' in got['1d27/0601@3/7']
    assert (
        got['/nonexistent/walk.oni']
        == 'no OpenNI2 recording /nonexistent/walk.oni (the file does not exist)')


def test_missing_library_says_how_to_install_it(tmp_path):
    got = _run(
        f"""
        import json
        from guidance_nodes.drivers import openni_source
        from guidance_nodes.drivers.source import DriverMissing
        # as on a machine without libopenni2-0
        openni_source.LIBRARY_NAME = 'libOpenNI2-not-here.so'
        try:
            openni_source.OpenNISource(library_dir={str(tmp_path)!r}).open()
        except DriverMissing as err:
            print(json.dumps(dict(message=str(err))))
    """,
        env={'OPENNI2_REDIST64': '', 'OPENNI2_REDIST': ''},
    )
    assert got['message'].startswith(
        f'the OpenNI2 library libOpenNI2-not-here.so was not found (looked in {tmp_path}, '
    )
    assert 'sudo apt install libopenni2-0' in got['message']


@needs_openni
def test_real_frames_from_the_openni2_software_device():
    got = _run("""
        import json, time
        import numpy as np
        from guidance_nodes.drivers.openni_source import OpenNISource
        source = OpenNISource(uri='Dummy')
        source.open()
        frames = [source.read() for _ in range(10)]
        source.close()
        source.open()                     # reopening is what a reconnection does
        again = source.read()
        source.close()
        stamps = [s for s, _ in frames]
        arrays = [a for _, a in frames]
        print(json.dumps(dict(
            warnings=source.warnings, shapes=sorted({a.shape for a in arrays}),
            dtypes=sorted({str(a.dtype) for a in arrays}),
            zeros=[float((a == 0).mean()) for a in arrays], max=[int(a.max()) for a in arrays],
            distinct=len({a.tobytes() for a in arrays}), gaps_ms=np.diff(stamps).tolist(),
            stamp_vs_now_s=(time.time_ns() - again[0]) / 1e9, again_shape=list(again[1].shape))))
    """)
    assert (
        got['shapes'] == [[240, 320]] and got['dtypes'] == ['uint16']
        and got['again_shape'] == [240, 320])
    assert any('refused depth mode 640x480 @ 30 fps' in w and 'it streams 320x240' in w
               for w in got['warnings'])
    assert all(0.0 < z < 1.0 for z in got['zeros'])          # returns and holes in every frame
    assert all(500 < m < 10000 for m in got['max'])          # millimetres, not 0.1 mm or shifts
    # a moving scene: new frames, not one repeated
    assert got['distinct'] >= 9
    gaps_ms = sorted(g / 1e6 for g in got['gaps_ms'])
    assert 15 < gaps_ms[len(gaps_ms) // 2] < 60              # about 30 fps, stamped at capture
    assert 0 <= got['stamp_vs_now_s'] < 5                    # host clock
