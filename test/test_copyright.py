# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Every Python file opens with the project's copyright and licence lines (Apache-2.0, as LICENSE).

ament_copyright has no wheel on PyPI, so this is the same check written here: the first lines of
each file (after a shebang) name the copyright holder and the SPDX licence identifier.
"""
from pathlib import Path

import pytest

from test_flake8 import PYTHON_DIRS, ROOT

COPYRIGHT_PREFIX = '# Copyright '
LICENCE_LINE = '# SPDX-License-Identifier: Apache-2.0'


def _python_files() -> list[Path]:
    files = []
    for name in PYTHON_DIRS:
        path = ROOT / name
        files += [path] if path.is_file() else sorted(path.rglob('*.py'))
    return files


def _header(path: Path) -> list[str]:
    lines = path.read_text(encoding='utf-8').splitlines()[:3]
    return lines[1:] if lines and lines[0].startswith('#!') else lines[:2]


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    missing = [str(p.relative_to(ROOT)) for p in _python_files()
               if len(_header(p)) < 2 or not _header(p)[0].startswith(COPYRIGHT_PREFIX)
               or _header(p)[1] != LICENCE_LINE]
    assert not missing, f'{len(missing)} files without the copyright and licence lines: {missing}'


def test_licence_file_is_the_one_package_xml_names():
    assert 'Apache License' in (ROOT / 'LICENSE').read_text(encoding='utf-8')
    assert '<license>Apache-2.0</license>' in (ROOT / 'package.xml').read_text(encoding='utf-8')
