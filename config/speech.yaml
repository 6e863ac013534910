# speech: /guidance/command -> espeak-ng
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/speech.py (SpeechOptions) and of the node module's
# wiring parameters; `ros2 param describe /speech NAME` shows them.
speech:
  ros__parameters: {}
