"""espeak-ng to WAV files: one file per command, speech of a plausible length, never blocking."""
from __future__ import annotations

import shutil
import time
import wave

import pytest

from guidance_nodes.speech import Speaker, SpeechOptions

needs_espeak = pytest.mark.skipif(shutil.which('espeak-ng') is None, reason='espeak-ng is not installed')


def duration_s(path) -> float:
    with wave.open(str(path)) as w:
        return w.getnframes() / w.getframerate()


@needs_espeak
def test_writes_one_wav_per_command_holding_speech(tmp_path):
    speaker = Speaker(wav_dir=tmp_path)
    started = time.monotonic()
    for text in ('Front 7', 'Stop, Front 1, Left 3'):
        assert speaker.say(text)
    assert time.monotonic() - started < 0.2          # say() only queues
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


@needs_espeak
def test_to_the_speaker_a_newer_command_replaces_a_waiting_one(tmp_path):
    # A slow 'espeak-ng' (a script that records what it was asked) makes the queue visible.
    log = tmp_path / 'said.txt'
    fake = tmp_path / 'slow-espeak'
    fake.write_text(f'#!/bin/sh\nsleep 0.5\nfor last; do :; done\necho "$last" >> {log}\n')
    fake.chmod(0o755)
    speaker = Speaker(options=SpeechOptions(executable=str(fake)))
    for text in ('Front 7', 'Left 3', 'Right max'):
        speaker.say(text)
        time.sleep(0.05)
    assert speaker.wait_idle(10.0)
    assert log.read_text().split('\n')[:-1] == ['Front 7', 'Right max']


def test_without_espeak_it_says_so_and_ignores_commands(tmp_path):
    speaker = Speaker(wav_dir=tmp_path, options=SpeechOptions(executable='no-such-espeak-ng'))
    assert not speaker.available and 'no-such-espeak-ng' in speaker.unavailable_reason
    assert speaker.say('Front 7') is False
    assert not list(tmp_path.iterdir())


def test_espeak_stands_in_for_a_missing_espeak_ng(tmp_path, monkeypatch):
    """rosdep's key is `espeak` (espeak-ng has none): its program takes the same command line."""
    bin_dir = tmp_path / 'bin'
    bin_dir.mkdir()
    (bin_dir / 'espeak').write_text('#!/bin/sh\nexit 0\n')
    (bin_dir / 'espeak').chmod(0o755)
    monkeypatch.setenv('PATH', str(bin_dir))
    speaker = Speaker(options=SpeechOptions(executable='espeak-ng'))
    assert speaker.available and speaker._path == str(bin_dir / 'espeak')
    assert not Speaker(options=SpeechOptions(executable='espeak-ng-other')).available
