# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The package's error classes: one base, a few specific kinds."""


class GuidanceError(Exception):
    """Base of every error this package raises on purpose."""


class RigError(GuidanceError):
    """The rig file is missing, malformed or inconsistent."""


class CalibrationError(GuidanceError):
    """A calibration (OCamCalib file, camera model) cannot be used."""
