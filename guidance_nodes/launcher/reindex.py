# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
`guidance-launch reindex BAG`.

A recording cut off before it was finished opens again (as `ros2 bag reindex`).

A recorder killed with SIGKILL (or by a power cut) leaves its database without metadata.yaml,
and nothing opens it. reindex reads what the storage file holds (bag_salvage) and writes the
metadata.yaml rosbag2 and rosbags need, next to it; no recorded byte is rewritten. A sqlite3
database killed within a write has a hot journal: sqlite rolls the unfinished last write back (as
it does for any client that opens it), which loses at most that write's second: the recorder
commits at least every second (launcher/record.py). An mcap file cut off anywhere is indexed up to
its last complete record (replay reads it record by record).
A folder whose metadata.yaml exists is left alone (nothing is overwritten).
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from pathlib import Path

from guidance_nodes.bag_reading import bag_info
from guidance_nodes.bag_reading import BagError
from guidance_nodes.bag_salvage import metadata
from guidance_nodes.bag_salvage import Salvage
from guidance_nodes.bag_salvage import scan_mcap
from guidance_nodes.bag_salvage import scan_sqlite
import yaml


@dataclass(frozen=True)
class Reindexed:
    path: Path
    salvage: Salvage

    def summary(self) -> str:
        s = self.salvage
        span_s = 0.0 if s.start_ns is None else (s.end_ns - s.start_ns) / 1e9
        lines = [
            f'{self.path}: metadata.yaml written: {s.message_count} messages on {len(s.topics)}'
            f' topics, {span_s:.1f} s, from {s.file.name}']
        if s.recovered:
            lines.append(
                '  the recording was killed within a write: that unfinished last write (at most'
                ' its last second) is not in it')
        if s.damage:
            lines.append(f'  the readable part ends where {s.damage}')
        return '\n'.join(lines)


def _storage_file(path: Path) -> Path:
    if not path.is_dir():
        raise BagError(f'{path}: no such folder (a rosbag2 recording is a folder)')
    files = sorted(p for p in path.iterdir() if p.suffix in ('.db3', '.mcap'))
    if not files:
        raise BagError(f'{path}: no .db3 or .mcap file in it: nothing to reindex')
    if len(files) > 1:
        raise BagError(f'{path}: several storage files ({", ".join(p.name for p in files)}): '
                       f'reindex takes one recording')
    return files[0]


def reindex(path: Path | str) -> Reindexed:
    """Write BAG/metadata.yaml from its storage file; BagError with the reason when it cannot."""
    path = Path(path)
    meta = path / 'metadata.yaml'
    if meta.exists():
        try:
            bag_info(path)
        except BagError as err:
            raise BagError(f'{meta} exists but the bag does not open ({err}); move metadata.yaml '
                           f'away to rebuild it (it is never overwritten)') from None
        raise BagError(f'{path} opens as it is (its metadata.yaml exists): nothing to reindex')
    storage = _storage_file(path)
    salvage = (
        scan_mcap(storage) if storage.suffix == '.mcap' else scan_sqlite(storage, recover=True)
    )
    if storage.suffix == '.db3' and salvage.damage:
        raise BagError(f'{storage}: {salvage.damage}')
    if not salvage.topics:
        raise BagError(f'{storage}: no topic in it' + (f' ({salvage.damage})' if salvage.damage
                                                       else ''))
    text = yaml.safe_dump(metadata(salvage), sort_keys=False)
    temporary = path / f'.metadata.yaml.reindex-{os.getpid()}'
    temporary.write_text(text)
    try:
        # all at once (a reader never sees half a file), and never over another
        os.link(temporary, meta)
    except FileExistsError:
        raise BagError(f'{meta} appeared meanwhile: left as it is') from None
    finally:
        temporary.unlink()
    return Reindexed(path, salvage)


__all__ = ['Reindexed', 'reindex']
