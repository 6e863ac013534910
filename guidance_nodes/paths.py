"""Where the package's config/ and bags/ folders are, in a source tree or a colcon install."""
from __future__ import annotations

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


def shared_data_dir() -> Path:
    """../shared/data/real beside the repository (real test frames; never copied in)."""
    return _SOURCE_ROOT.parent / 'shared' / 'data' / 'real'
