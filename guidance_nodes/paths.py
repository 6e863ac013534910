"""Where the package's config/ and bags/ folders are, in a source tree or a colcon install,
and the project's shared folder (the contract's tools and the real test frames)."""
from __future__ import annotations

import functools
import os
import subprocess
from pathlib import Path

PACKAGE = 'guidance_nodes'
_SOURCE_ROOT = Path(__file__).resolve().parent.parent


def _share_dir() -> Path | None:
    """share/guidance_nodes of a colcon install, found through the ament resource index layout."""
    for prefix in (Path(__file__).resolve().parents[i] for i in range(3, 7)):
        share = prefix / 'share' / PACKAGE
        if (share / 'package.xml').is_file():
            return share
    return None


def source_root() -> Path:
    return _SOURCE_ROOT


def config_dir() -> Path:
    local = _SOURCE_ROOT / 'config'
    if local.is_dir():
        return local
    share = _share_dir()
    return share / 'config' if share else local


def default_rig_file() -> Path:
    return config_dir() / 'rig.yaml'


def bags_dir() -> Path:
    local = _SOURCE_ROOT / 'bags'
    if local.is_dir():
        return local
    share = _share_dir()
    return share / 'bags' if share else local


SHARED_DIR_ENV = 'GUIDANCE_SHARED_DIR'


def shared_dir() -> Path:
    """The shared folder: $GUIDANCE_SHARED_DIR, else ../shared beside this repository, else beside
    the local repository this one was cloned from (a clean clone made in a temporary folder)."""
    if os.environ.get(SHARED_DIR_ENV):
        return Path(os.environ[SHARED_DIR_ENV])
    beside = _SOURCE_ROOT.parent / 'shared'
    if beside.is_dir():
        return beside
    origin = _local_origin()
    return origin.parent / 'shared' if origin and (origin.parent / 'shared').is_dir() else beside


@functools.lru_cache(maxsize=1)
def _local_origin() -> Path | None:
    """The remote 'origin' of this source tree when it is a folder on this machine."""
    try:
        url = subprocess.run(['git', '-C', str(_SOURCE_ROOT), 'config', '--get', 'remote.origin.url'],
                             capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    path = Path(url.removeprefix('file://')) if url and '://' not in url.replace('file://', '') else None
    return path.resolve() if path and path.is_dir() else None


def shared_data_dir() -> Path:
    """shared/data/real (real test frames; never copied into the repository)."""
    return shared_dir() / 'data' / 'real'


def check_contract_tool() -> Path:
    """shared/tools/check_contract.py, the contract's own checker of a recorded output bag."""
    return shared_dir() / 'tools' / 'check_contract.py'
