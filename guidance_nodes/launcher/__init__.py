# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""guidance-launch: supervised live graph, bag replay and recording, and the demo."""
