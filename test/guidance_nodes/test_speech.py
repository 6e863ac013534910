# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""espeak-ng to WAV files: one file per command, speech of a plausible length, never blocking."""
from __future__ import annotations

import shutil
import time
import wave

from guidance_nodes.speech import Speaker
from guidance_nodes.speech import SpeechOptions
import pytest

needs_espeak = pytest.mark.skipif(shutil.which('espeak-ng') is None,
                                  reason='espeak-ng is not installed')


def duration_s(path) -> float:
    with wave.open(str(path)) as w:
        return w.getnframes() / w.getframerate()


@needs_espeak
def test_writes_one_wav_per_command_holding_speech(tmp_path):
    speaker = Speaker(wav_dir=tmp_path)
    for text in ('Front 7', 'Stop, Front 1, Left 3'):
        assert speaker.say(text)
    assert speaker.wait_idle(20.0)
    files = sorted(tmp_path.glob('*.wav'))
    assert [f.name for f in files] == ['0001_Front_7.wav', '0002_Stop_Front_1_Left_3.wav']
    short, long = (duration_s(f) for f in files)
    # 2 words take about half a second to a second and a half; 5 words about twice that.
    assert 0.4 < short < 2.5 and 1.0 < long < 5.0 and long > short
    assert all(u.returncode == 0 for u in speaker.spoken)


@needs_espeak
def test_never_overwrites_existing_files(tmp_path):
    (tmp_path / '0001_Front_7.wav').write_bytes(b'a recording of the user')
    speaker = Speaker(wav_dir=tmp_path)
    speaker.say('Front 7')
    assert speaker.wait_idle(20.0)
    assert (tmp_path / '0001_Front_7.wav').read_bytes() == b'a recording of the user'
    assert duration_s(tmp_path / '0002_Front_7.wav') > 0.3


def _gated_espeak(folder) -> tuple:
    """Make an 'espeak-ng' that notes what it was asked, then holds until `release` exists."""
    started, said, release = folder / 'started.txt', folder / 'said.txt', folder / 'release'
    fake = folder / 'gated-espeak'
    fake.write_text(f'#!/bin/sh\nfor last; do :; done\necho "$last" >> {started}\n'
                    f'while [ ! -e {release} ]; do sleep 0.01; done\necho "$last" >> {said}\n')
    fake.chmod(0o755)
    return fake, started, said, release


def _lines(path) -> list[str]:
    return path.read_text().splitlines() if path.exists() else []


def _wait_for(predicate, timeout_s: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while not predicate() and time.monotonic() < deadline:
        time.sleep(0.01)
    return predicate()


def test_say_returns_while_espeak_ng_is_still_speaking(tmp_path):
    fake, started, said, release = _gated_espeak(tmp_path)
    speaker = Speaker(options=SpeechOptions(executable=str(fake)))
    # returned, though espeak-ng cannot finish yet
    assert speaker.say('Front 7')
    assert _wait_for(lambda: _lines(started) == ['Front 7']) and _lines(said) == []
    release.touch()
    assert speaker.wait_idle(10.0) and _lines(said) == ['Front 7']


def test_to_the_speaker_a_newer_command_replaces_a_waiting_one(tmp_path):
    fake, started, said, release = _gated_espeak(tmp_path)
    speaker = Speaker(options=SpeechOptions(executable=str(fake)))
    speaker.say('Front 7')
    assert _wait_for(lambda: _lines(started) == ['Front 7'])   # being spoken: the next ones wait
    speaker.say('Left 3')
    speaker.say('Right max')                                   # replaces 'Left 3' in the queue
    release.touch()
    assert speaker.wait_idle(10.0)
    assert _lines(said) == ['Front 7', 'Right max']


def test_without_espeak_it_says_so_and_ignores_commands(tmp_path):
    speaker = Speaker(wav_dir=tmp_path, options=SpeechOptions(executable='no-such-espeak-ng'))
    assert not speaker.available and 'no-such-espeak-ng' in speaker.unavailable_reason
    assert speaker.say('Front 7') is False
    assert not list(tmp_path.iterdir())


def test_espeak_stands_in_for_a_missing_espeak_ng(tmp_path, monkeypatch):
    """The rosdep key is `espeak` (espeak-ng has none): its program takes the same command line."""
    bin_dir = tmp_path / 'bin'
    bin_dir.mkdir()
    (bin_dir / 'espeak').write_text('#!/bin/sh\nexit 0\n')
    (bin_dir / 'espeak').chmod(0o755)
    monkeypatch.setenv('PATH', str(bin_dir))
    speaker = Speaker(options=SpeechOptions(executable='espeak-ng'))
    assert speaker.available and speaker._path == str(bin_dir / 'espeak')
    assert not Speaker(options=SpeechOptions(executable='espeak-ng-other')).available


def test_to_the_speaker_a_door_announcement_is_never_dropped_nor_drops_the_way(tmp_path):
    fake, started, said, release = _gated_espeak(tmp_path)
    speaker = Speaker(options=SpeechOptions(executable=str(fake)))
    speaker.say('Front 7')
    assert _wait_for(lambda: _lines(started) == ['Front 7'])   # being spoken: the next ones wait
    speaker.say('Stop, Front 1, Left 3')
    speaker.say('Door Left 3')                                 # does not replace the blocked way
    # replaces the way in its place, not the door
    speaker.say('Stop, Front 1, Right 3')
    release.touch()
    assert speaker.wait_idle(10.0)
    assert _lines(said) == ['Front 7', 'Stop, Front 1, Right 3', 'Door Left 3']
