# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Camera models, the floor frame, the floor area rays cover and projection tables (pure numpy)."""
