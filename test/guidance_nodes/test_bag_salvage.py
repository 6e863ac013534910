# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
bag_salvage.

A cut-off mcap is read up to its last complete record; metadata rebuilt from what is there.
"""
from __future__ import annotations

import shutil

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_reading import messages
from guidance_nodes.bag_salvage import metadata
from guidance_nodes.bag_salvage import scan_mcap
from guidance_nodes.bag_salvage import scan_sqlite
import pytest
import yaml

MCAP_BAG = paths.bags_dir() / 'indoor4_dim'            # chunked mcap, written by rosbags


def _cut_copy(tmp_path, fraction: float):
    bag = tmp_path / f'cut{int(fraction * 1000)}'
    shutil.copytree(MCAP_BAG, bag)
    mcap = next(bag.glob('*.mcap'))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:int(len(data) * fraction)])
    return bag


def test_a_whole_mcap_scans_as_its_index_says():
    salvage = scan_mcap(next(MCAP_BAG.glob('*.mcap')))
    info = bag_info(MCAP_BAG)
    assert not salvage.damage and salvage.message_count == sum(info.counts.values())
    assert {t.name: t.msgtype for t in salvage.topics.values()} == info.topics


@pytest.mark.parametrize('fraction', [0.02, 0.3, 0.61, 0.9])
def test_a_cut_off_mcap_reads_up_to_its_damage_and_says_where(tmp_path, fraction):
    bag = _cut_copy(tmp_path, fraction)
    with pytest.raises(BagError, match='cannot open'):
        bag_info(bag)                                   # without on_damage: the old refusal
    notes: list[str] = []
    whole = {m.stamp_ns for m in messages(MCAP_BAG, (topics.DEPTH_IMAGE,), deserialise=False)}
    read = list(messages(bag, (topics.DEPTH_IMAGE,), on_damage=notes.append))
    assert (
        notes and 'record by record' in notes[-1] and 'the file ends inside a record' in notes[-1]
    )
    # A prefix of the whole bag's frames, each intact (it deserialises to a full depth image).
    assert [m.stamp_ns for m in read] == sorted(whole)[:len(read)]
    assert all(m.msg.height == 480 and len(m.msg.data) == m.msg.step * m.msg.height for m in read)
    assert len(read) >= int(fraction * len(whole)) - 2


def test_metadata_of_a_salvage_opens_in_rosbags(tmp_path):
    bag = _cut_copy(tmp_path, 0.61)
    (bag / 'metadata.yaml').unlink()
    salvage = scan_mcap(next(bag.glob('*.mcap')))
    (bag / 'metadata.yaml').write_text(yaml.safe_dump(metadata(salvage)))
    notes: list[str] = []
    # the index still lacks its summary: scanned again
    info = bag_info(bag, on_damage=notes.append)
    assert sum(info.counts.values()) == salvage.message_count and notes


def test_a_sqlite_recording_is_counted_as_its_index_says(tmp_path):
    from guidance_nodes.launcher.record import BagRecorder
    recorder = BagRecorder(tmp_path / 'rec', {topics.DEPTH_IMAGE: 'sensor_msgs/msg/Image'})
    for m in messages(MCAP_BAG, (topics.DEPTH_IMAGE,), deserialise=False):
        recorder.write(topics.DEPTH_IMAGE, m.data, timestamp_ns=m.log_ns)
    recorder.close()
    scanned = scan_sqlite(next((tmp_path / 'rec').glob('*.db3')), recover=False)
    info = bag_info(tmp_path / 'rec')
    assert not scanned.damage and not scanned.recovered
    assert scanned.message_count == info.counts[topics.DEPTH_IMAGE] == 10
    assert (scanned.start_ns, scanned.end_ns + 1) == (info.start_ns, info.end_ns)
