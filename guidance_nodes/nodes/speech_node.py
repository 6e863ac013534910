# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
speech: /guidance/command -> espeak-ng (the speaker, or one WAV file per command in wav_dir).

Speaking runs in a worker thread: the subscription callback only queues the text. Without
espeak-ng the node says so once (log and /diagnostics) and stays up. Parameters: enabled and
wav_dir (read-only) and SpeechOptions (a change starts a new speaker).
"""
from __future__ import annotations

import collections
import sys

from guidance_nodes import topics
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import declare_options
from guidance_nodes.ros_support.parameters import declare_parameters
from guidance_nodes.ros_support.parameters import ParamSpec
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.speech import Speaker
from guidance_nodes.speech import SpeechOptions
from guidance_nodes.speech import Utterance
from rclpy.node import Node
from std_msgs.msg import String

PARAMS = (
    ParamSpec('enabled', True, 'speak the commands at all', read_only=True),
    ParamSpec('wav_dir', '',
              'when set, write one WAV file per command into this folder instead of speaking',
              read_only=True),
)


class SpeechNode(Node):
    NODE_NAME = 'speech'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = declare_parameters(self, PARAMS)
        self.health = NodeHealth(self, 'speech')
        # filled by the speech thread
        self.done: collections.deque[Utterance] = collections.deque()
        self.speaker: Speaker | None = None
        self._use(declare_options(self, SpeechOptions(), on_change=self._use))
        self.create_subscription(String, topics.relative(topics.GUIDANCE_COMMAND),
                                 self._on_command, STREAM_QOS)
        self.create_timer(0.2, self._report)

    def _use(self, options: SpeechOptions) -> None:
        if self.speaker is not None:
            self.speaker.close()
        self.speaker = Speaker(wav_dir=self.p.wav_dir or None, on_done=self.done.append,
                               options=options)
        if not self.p.enabled:
            self.health.set_status('ok', 'speech disabled by parameter')
        elif not self.speaker.available:
            self.get_logger().warning(self.speaker.unavailable_reason)
            self.health.set_status('warn', self.speaker.unavailable_reason)
        else:
            target = f'WAV files in {self.p.wav_dir}' if self.p.wav_dir else 'the speaker'
            self.health.set_status('ok', f'speaking to {target}')

    def _on_command(self, msg: String) -> None:
        self.health.frame_in()
        if self.p.enabled and self.speaker.available and not self.speaker.say(msg.data):
            self.health.reject(f'nothing to say in {msg.data!r}')

    def _report(self) -> None:
        """Account for finished utterances (from the speech thread) in this node's thread."""
        while self.done:
            done = self.done.popleft()
            if done.returncode != 0 or (done.error and done.wav_path is None):
                # espeak-ng exits 0 even when it cannot open the audio device; its stderr says so.
                self.health.reject(
                    f'espeak-ng failed on {done.text!r}: {done.error or done.returncode}'
                )
            else:
                self.health.frame_out(done.latency_s)
                if done.wav_path is not None:
                    self.health.set_value('last_wav', done.wav_path)

    def destroy_node(self) -> None:
        self.speaker.close()
        super().destroy_node()


def main(args=None) -> int:
    return run_node(SpeechNode, args)


if __name__ == '__main__':
    sys.exit(main())
