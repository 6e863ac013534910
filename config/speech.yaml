# speech: /guidance/command -> espeak-ng
speech:
  ros__parameters:
    enabled: true
    wav_dir: ''                  # set to a folder to write one WAV per command instead of speaking
    executable: espeak-ng
    voice: ''
    words_per_minute: 0          # 0: espeak-ng's default
