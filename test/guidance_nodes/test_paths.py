"""paths: the shared folder is found beside the repository, beside its origin, or where told."""
from __future__ import annotations

import subprocess
import sys

from guidance_nodes import paths

_PROBE = 'from guidance_nodes import paths; print(paths.shared_dir())'


def _shared_dir_of(root, env=None) -> str:
    run = subprocess.run([sys.executable, '-c', _PROBE], cwd=root, capture_output=True, text=True,
                         env=env, timeout=60)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


def test_a_clone_in_a_temporary_folder_finds_the_shared_folder_beside_its_origin(tmp_path):
    origin = tmp_path / 'work' / 'main'
    (tmp_path / 'work' / 'shared' / 'tools').mkdir(parents=True)
    (origin / 'guidance_nodes').mkdir(parents=True)
    (origin / 'guidance_nodes' / 'paths.py').write_text(open(paths.__file__).read())
    (origin / 'guidance_nodes' / '__init__.py').write_text('')
    subprocess.run(['git', 'init', '-q', str(origin)], check=True)
    clone = tmp_path / 'elsewhere' / 'clone'
    subprocess.run(['git', 'clone', '-q', str(origin), str(clone)], check=True, capture_output=True)
    (clone / 'guidance_nodes').mkdir(exist_ok=True)
    (clone / 'guidance_nodes' / 'paths.py').write_text(open(paths.__file__).read())
    (clone / 'guidance_nodes' / '__init__.py').write_text('')
    env = {'PATH': '/usr/bin:/bin', 'PYTHONPATH': str(clone)}
    assert _shared_dir_of(clone, env) == str((tmp_path / 'work' / 'shared').resolve())
    told = tmp_path / 'told'
    assert _shared_dir_of(clone, {**env, paths.SHARED_DIR_ENV: str(told)}) == str(told)


def test_the_check_contract_tool_lies_in_the_shared_folder():
    assert paths.check_contract_tool() == paths.shared_dir() / 'tools' / 'check_contract.py'
