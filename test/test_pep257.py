# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""ament_pep257 over the package's Python, with ament's convention."""
from ament_pep257.main import main
import pytest

from test_flake8 import PYTHON_DIRS, ROOT


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = main(argv=[str(ROOT / name) for name in PYTHON_DIRS])
    assert rc == 0, 'Found code style errors / warnings'
