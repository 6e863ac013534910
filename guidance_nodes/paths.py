# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Where the package's config/, bags/ and launch/ folders are.

In a source tree or a colcon install (share/guidance_nodes/), and the optional shared folder (the
contract's checker, more real frames).
"""
from __future__ import annotations

import os
from pathlib import Path

PACKAGE = 'guidance_nodes'
_SOURCE_ROOT = Path(__file__).resolve().parent.parent
SHARED_DIR_ENV = 'GUIDANCE_SHARED_DIR'


def _share_dir() -> Path | None:
    """share/guidance_nodes of a colcon (or pip --prefix) install, beside its lib/ folder."""
    for prefix in (Path(__file__).resolve().parents[i] for i in range(3, 7)):
        share = prefix / 'share' / PACKAGE
        if (share / 'package.xml').is_file():
            return share
    return None


def source_root() -> Path:
    return _SOURCE_ROOT


def _package_folder(name: str) -> Path:
    """<source tree>/name when there is one, else share/guidance_nodes/name of the install."""
    local = _SOURCE_ROOT / name
    if local.is_dir():
        return local
    share = _share_dir()
    return share / name if share else local


def config_dir() -> Path:
    return _package_folder('config')


def default_rig_file() -> Path:
    return config_dir() / 'rig.yaml'


def bags_dir() -> Path:
    return _package_folder('bags')


def launch_dir() -> Path:
    return _package_folder('launch')


def shared_dir() -> Path:
    """
    Return the shared folder.

    $GUIDANCE_SHARED_DIR, else ../shared beside this source tree. Only tests and benchmarks use it,
    and they skip what needs it when it is absent (a clone on its own).
    """
    told = os.environ.get(SHARED_DIR_ENV)
    return Path(told) if told else _SOURCE_ROOT.parent / 'shared'


def shared_data_dir() -> Path:
    """shared/data/real: the full set of real test frames."""
    return shared_dir() / 'data' / 'real'


def real_data(name: str) -> Path:
    """
    One set of real test frames.

    The repository's own copy (test/data/real/<name>, the sets whose licences allow it, with their
    SOURCE.md), else the shared folder's.
    """
    own = _SOURCE_ROOT / 'test' / 'data' / 'real' / name
    return own if own.is_dir() else shared_data_dir() / name


def real_data_sets() -> list[Path]:
    """Every set of real test frames: the repository's own, then the shared folder's other ones."""
    own_root = _SOURCE_ROOT / 'test' / 'data' / 'real'
    own = sorted(p for p in own_root.iterdir() if p.is_dir()) if own_root.is_dir() else []
    shared = sorted(p for p in shared_data_dir().iterdir()
                    if p.is_dir()) if shared_data_dir().is_dir() else []
    return own + [p for p in shared if p.name not in {o.name for o in own}]


def check_contract_tool() -> Path:
    """shared/tools/check_contract.py, the contract's own checker of a recorded output bag."""
    return shared_dir() / 'tools' / 'check_contract.py'
