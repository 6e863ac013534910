# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Test-only: a BagRecorder that records numbered messages until it is killed.

    python recorder_peer.py OUT_BAG

It prints 'WROTE <n> <unix ns>' after handing message n to the recorder.

Each message is a std_msgs/String of 100 kB starting with its number, written every 10 ms.
"""

from __future__ import annotations

from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[3]))   # the repository, for a bare run

from guidance_nodes.launcher.record import BagRecorder  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from std_msgs.msg import String  # noqa: E402

PAYLOAD = 'x' * 100_000


def main() -> int:
    recorder = BagRecorder(Path(sys.argv[1]), {'/numbers': 'std_msgs/msg/String'})
    n = 0
    while True:
        recorder.write('/numbers', serialize_message(String(data=f'{n} {PAYLOAD}')))
        print(f'WROTE {n} {time.time_ns()}', flush=True)
        n += 1
        time.sleep(0.01)


if __name__ == '__main__':
    sys.exit(main())
