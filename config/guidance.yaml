# guidance: /free_space/grid -> /guidance/sectors and /guidance/command
guidance:
  ros__parameters:
    bin_hysteresis_m: 0.1        # a distance must pass a bin edge by this much to change bin
    repeat_interval_s: 3.0       # repeat an unchanged command after this long (capture time)
    front_preference_bins: 1     # Front is spoken when within this many bins of the best
