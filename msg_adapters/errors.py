# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""The one exception type for malformed ROS messages (and arrays that cannot become one)."""


class MessageError(ValueError):
    """
    A message is malformed or unsupported: wrong size, unknown encoding, NaN transform, ...

    The text names facts of the message itself (encoding, sizes, field names), never a topic,
    so that a node can prefix its own context and publish it as a log line and a diagnostic.
    """
