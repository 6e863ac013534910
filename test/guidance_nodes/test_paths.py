# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
paths.

The shared folder is where told or beside the source tree, never guessed from a git remote; real
test frames come from the repository's own copies first.
"""
from __future__ import annotations

import subprocess
import sys

from guidance_nodes import paths

_PROBE = (
    'from guidance_nodes import paths; print(paths.shared_dir());'
    ' print(paths.real_data("ocam_corridor_komatsu"))')


def _probe(root, env) -> list[str]:
    run = subprocess.run([sys.executable, '-c', _PROBE], cwd=root, capture_output=True, text=True,
                         env=env, timeout=60)
    assert run.returncode == 0, run.stderr
    return run.stdout.split()


def _source_tree(root, *, own_data: bool) -> None:
    (root / 'guidance_nodes').mkdir(parents=True)
    (root / 'guidance_nodes' / 'paths.py').write_text(open(paths.__file__).read())
    (root / 'guidance_nodes' / '__init__.py').write_text('')
    if own_data:
        (root / 'test' / 'data' / 'real' / 'ocam_corridor_komatsu').mkdir(parents=True)


def test_a_clone_elsewhere_does_not_look_beside_its_origin(tmp_path):
    origin = tmp_path / 'work' / 'main'
    (tmp_path / 'work' / 'shared' / 'tools').mkdir(parents=True)
    _source_tree(origin, own_data=False)
    subprocess.run(['git', 'init', '-q', str(origin)], check=True)
    clone = tmp_path / 'elsewhere' / 'clone'
    subprocess.run(['git', 'clone', '-q', str(origin), str(clone)], check=True,
                   capture_output=True)
    _source_tree(clone, own_data=False)
    env = {'PATH': '/usr/bin:/bin', 'PYTHONPATH': str(clone)}
    shared, komatsu = _probe(clone, env)
    # beside the clone, absent: no guess
    assert shared == str(tmp_path / 'elsewhere' / 'shared')
    assert komatsu == str(
        tmp_path / 'elsewhere' / 'shared' / 'data' / 'real' / 'ocam_corridor_komatsu'
    )
    told = tmp_path / 'told'
    assert _probe(clone, {**env, paths.SHARED_DIR_ENV: str(told)})[0] == str(told)


def test_the_repositorys_own_frames_come_first(tmp_path):
    tree = tmp_path / 'repo'
    _source_tree(tree, own_data=True)
    _shared, komatsu = _probe(tree, {'PATH': '/usr/bin:/bin', 'PYTHONPATH': str(tree),
                                     paths.SHARED_DIR_ENV: str(tmp_path / 'shared')})
    assert komatsu == str(tree / 'test' / 'data' / 'real' / 'ocam_corridor_komatsu')


def test_real_data_sets_lists_each_set_once_own_first():
    sets = paths.real_data_sets()
    names = [s.name for s in sets]
    assert len(names) == len(set(names)) and 'ds_outdoor_komatsu' in names
    assert all(s.parent == paths.source_root() / 'test' / 'data' / 'real' for s in sets
               if (paths.source_root() / 'test' / 'data' / 'real' / s.name).is_dir())


def test_the_check_contract_tool_lies_in_the_shared_folder():
    assert paths.check_contract_tool() == paths.shared_dir() / 'tools' / 'check_contract.py'
