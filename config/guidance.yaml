# guidance: /free_space/grid -> /guidance/sectors and /guidance/command
# Only values that differ from the defaults belong here. The defaults, ranges and descriptions
# are those of guidance_nodes/voice_command.py (VoiceOptions) and of the node module's
# wiring parameters; `ros2 param describe /guidance NAME` shows them.
guidance:
  ros__parameters: {}
