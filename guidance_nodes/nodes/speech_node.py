"""speech: /guidance/command -> espeak-ng (the speaker, or one WAV file per command in wav_dir).

Speaking runs in a worker thread: the subscription callback only queues the text. Without
espeak-ng the node says so once (log and /diagnostics) and stays up.
"""
from __future__ import annotations

import collections
import sys

from rclpy.node import Node
from std_msgs.msg import String

from guidance_nodes import topics
from guidance_nodes.ros_support.diagnostics import NodeHealth
from guidance_nodes.ros_support.parameters import ParamSpec, declare_parameters
from guidance_nodes.ros_support.qos import STREAM_QOS
from guidance_nodes.ros_support.runner import run_node
from guidance_nodes.speech import Speaker, SpeechOptions, Utterance

PARAMS = (
    ParamSpec('enabled', True, 'speak the commands at all'),
    ParamSpec('wav_dir', '', 'when set, write one WAV file per command into this folder instead of speaking'),
    ParamSpec('executable', 'espeak-ng', 'the espeak-ng program'),
    ParamSpec('voice', '', 'espeak-ng voice (-v); empty: its default'),
    ParamSpec('words_per_minute', 0, 'espeak-ng speed (-s); 0: its default'),
)


class SpeechNode(Node):
    NODE_NAME = 'speech'

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        self.p = p = declare_parameters(self, PARAMS)
        self.health = NodeHealth(self, 'speech')
        self.done: collections.deque[Utterance] = collections.deque()   # filled by the speech thread
        self.speaker = Speaker(wav_dir=p.wav_dir or None, on_done=self.done.append,
                               options=SpeechOptions(p.executable, p.voice, p.words_per_minute))
        if not p.enabled:
            self.health.set_status('ok', 'speech disabled by parameter')
        elif not self.speaker.available:
            self.get_logger().warning(self.speaker.unavailable_reason)
            self.health.set_status('warn', self.speaker.unavailable_reason)
        else:
            target = f'WAV files in {p.wav_dir}' if p.wav_dir else 'the speaker'
            self.health.set_status('ok', f'speaking to {target}')
        self.create_subscription(String, topics.GUIDANCE_COMMAND, self._on_command, STREAM_QOS)
        self.create_timer(0.2, self._report)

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
                self.health.reject(f'espeak-ng failed on {done.text!r}: {done.error or done.returncode}')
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
