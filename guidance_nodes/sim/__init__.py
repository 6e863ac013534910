# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Rig simulator: scenes, sensors and bag writing for the regression bags."""
