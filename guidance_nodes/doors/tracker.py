# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Doors across captures: associate, confirm, smooth, drop (pure, no rclpy; stamps in integer ns).

    tracker = DoorTracker(options=TrackerOptions())
    published = tracker.update(stamp_ns, result)      # result: DoorResult of this capture, or None

A door the detector verified in one capture and not the next would make a flickering
announcement. Each verified door continues a track: the track's pose is predicted to this
capture's stamp (pose_filter: constant velocity in user_footprint, over time, no odometry) and
the door must lie within a gate around the prediction in position, yaw and width. The gate is
the detector's error plus a multiple of the prediction's uncertainty, so it follows time, not
capture counts: 1 m (its cap) after a 3 Hz capture (the wearer walks 0.35 m and sways), 0.7 m
after a 7.5 Hz one and 0.55 m after a 15 Hz one (0.07 m). A door outside every gate may still
reacquire the nearest unmeasured track within reacquire_distance_m (its smoothing starts again
there). A track is confirmed once
verified in confirm_captures captures within confirm_window_s, and forgotten when not verified
for drop_after_s. Its id never changes and is never reused: listeners announce a door once.

What is published for a confirmed door, given that every pose must be where the door is in THIS
capture (a pose > 0.3 m or > 20 deg off is a false door, the costliest error):
- verified in this capture: its smoothed pose (never further than max_offset_m from the
  measurement);
- not verified, but an unverified hypothesis of this capture (a pair of jambs on the wall, the
  verification failed) lies within hypothesis_distance_m plus the sigmas of its prediction
  (hypotheses_continue): the pose measured by that hypothesis, a measurement of this capture.
  Only a Two-line hypothesis measures both jambs; an unverified One-line one is a jamb and a guess
  of the side and width (one_line_continue, off by default: a guess on the wrong side of a jamb
  continued door3's track 0.7 m off, a guess on a tilted wall fit indoor6's 21 deg off);
- neither: nothing (coast_max_s 0). The track is kept, and the door comes back under its id. A
  prediction is no measurement: with the detector's scatter (0.05 m, 2 deg) the filter's pose
  one missed capture ahead is a false door in 27 % of cases at 3 Hz and 1.6 % at 7.5 Hz (max
  0.37 m), holding the last pose in 84 % at 3 Hz (benchmarks/eval_door_motion.py on the simulated
  walks). coast_max_s > 0 publishes the prediction while the last measurement is that recent.
"""
from __future__ import annotations

from dataclasses import asdict
from dataclasses import dataclass
from dataclasses import replace
import math

from guidance_nodes.doors import pose_filter
from guidance_nodes.doors.detector import Door
from guidance_nodes.doors.detector import DoorResult
from guidance_nodes.doors.detector import TWO_LINE
from guidance_nodes.doors.pose_filter import FilterOptions
from guidance_nodes.doors.pose_filter import NS_PER_S
from guidance_nodes.doors.pose_filter import PoseState
from guidance_nodes.errors import GuidanceError
from guidance_nodes.options import group
from guidance_nodes.options import option

VERIFIED = 'verified'        # evidence of a published door in this capture
HYPOTHESIS = 'hypothesis'
PREDICTED = 'predicted'
# One-line hypotheses whose jamb columns are this close stand at one jamb
JAMB_SAME_PX = 2.0
YAW_COST_M_PER_RAD = 1.0     # association cost of a yaw difference (20 deg ~ 0.35 m)


@dataclass(frozen=True)
class GateOptions:
    """
    Which door of a capture continues which track.

    Near its predicted pose in user_footprint. The gate is the detector's own error plus a multiple
    of the prediction's uncertainty, which grows with the time since the track was last measured
    (pose_filter): wide after 1/3 s, narrow after 1/15 s.
    """

    distance_m: float = option(
        0.3, "a door continues a track when its centre is within this of the track's "
        'predicted centre (m) ...', low=0.0, high=5.0)
    sigmas: float = option(
        2.5, "... plus this many standard deviations of the prediction's centre (and yaw)",
        low=0.0, high=10.0)
    max_distance_m: float = option(
        1.0, 'the gate is never wider than this (m): doors along a wall are further apart',
        low=0.0, high=10.0)
    yaw_deg: float = option(15.0,
                            'and its yaw within this of the predicted yaw (deg), plus the sigmas',
                            low=0.0, high=180.0)
    max_yaw_deg: float = option(25.0, 'the yaw gate is never wider than this (deg)', low=0.0,
                                high=180.0)
    width_m: float = option(0.3, "and its width within this of the track's (m)", low=0.0, high=5.0)
    reacquire_distance_m: float = option(
        1.2, 'a door outside every gate still continues the nearest track not '
        'measured in this capture within this of its prediction (m), with the '
        "gate's yaw and width; its filter starts again at the door (after a missed "
        '3 Hz capture a door can be 1.4 m off its prediction)', low=0.0, high=10.0)
    hypothesis_distance_m: float = option(
        0.25, 'an unverified hypothesis measures a confirmed door only within '
        'this of its predicted centre (m), plus the sigmas', low=0.0, high=5.0)


@dataclass(frozen=True)
class TrackerOptions:
    """
    Doors over captures.

    Association, confirmation, smoothing, coasting and dropping (stamp time).
    """

    enabled: bool = option(
        True, 'track doors over captures (false: publish every verified door of a capture '
        'at once, with a new id each time)')
    confirm_captures: int = option(2,
                                   'a door is published once verified in this many captures ...',
                                   low=1, high=50)
    confirm_window_s: float = option(1.5, '... within this long (s of stamp time)', low=0.0,
                                     high=60.0)
    drop_after_s: float = option(1.2, 'a door not verified for this long is forgotten (s)',
                                 low=0.0, high=60.0)
    coast_max_s: float = option(
        0.0, 'a confirmed door not measured in a capture is published at its predicted '
        'pose while its last measurement is at most this old (s; 0: never)', low=0.0, high=5.0)
    hypotheses_continue: bool = option(
        True, 'an unverified Two-line hypothesis of this capture within the gate '
        'measures a confirmed door (it is published there)')
    one_line_continue: bool = option(
        True, '... and so does an unverified One-line hypothesis (its side of the '
        'jamb and its width are guesses until verified: a guess on the wrong side '
        'is a door 0.7 m off)')
    guess_max_age_s: float = option(
        0.5, '... and only a door measured at most this long ago (s; one 3 Hz '
        'capture: after longer the prediction is no anchor for a guess)', low=0.0, high=10.0)
    max_offset_m: float = option(
        0.15, "the published centre is at most this far from this capture's measurement "
        '(m): a larger correction starts the smoothing again at the measurement', low=0.0, high=5.0
    )
    max_offset_deg: float = option(8.0, '... and the yaw at most this far (deg)', low=0.0,
                                   high=180.0)
    gate: GateOptions = group(GateOptions)
    smoothing: FilterOptions = group(FilterOptions)

    def __post_init__(self) -> None:
        if self.confirm_captures > 1 and self.confirm_window_s <= 0.0:
            raise GuidanceError('confirm_window_s must be > 0 when confirm_captures > 1')


@dataclass(frozen=True)
class TrackedDoor:
    """A confirmed door as published for one capture."""

    track_id: int                # the same while the door is tracked (the marker id)
    door: Door                   # where it is in this capture (filtered), user_footprint
    evidence: str                # VERIFIED, HYPOTHESIS or PREDICTED in this capture
    first_seen_ns: int           # its first verification
    confirmed_ns: int            # the capture that confirmed it
    newly_confirmed: bool        # confirmed by this capture


@dataclass
class _Track:
    """A door followed over captures (mutable; the tracker's own)."""

    track_id: int
    state: PoseState
    door: Door                   # the latest verified door (kind, score, height)
    first_seen_ns: int
    # stamps of the captures that verified it within the window, oldest first
    hits_ns: list[int]
    last_measured_ns: int        # verified, or continued by a hypothesis
    verifications: int           # all of them (the mean width and height are over these)
    width_sum_m: float
    height_sum_m: float
    confirmed_ns: int | None = None
    # the unverified hypothesis that measured it last, if it did
    hypothesis_door: Door | None = None

    @property
    def last_verified_ns(self) -> int:
        return self.hits_ns[-1]


@dataclass
class TrackerCounts:
    """For /diagnostics: what the tracker holds and has done."""

    tentative: int = 0
    confirmed: int = 0
    published: int = 0
    dropped: int = 0
    resets: int = 0
    hypothesis_measurements: int = 0
    predicted: int = 0
    restarts: int = 0            # filters started again: smoothing would have moved a door too far


class DoorTracker:
    """Stateful: feed it every answered capture in stamp order; it says which doors to publish."""

    def __init__(self, *, options: TrackerOptions = TrackerOptions(), first_id: int = 1) -> None:
        self.options = options
        self.counts = TrackerCounts()
        self._tracks: list[_Track] = []
        # never reused, also across resets (ids name doors to listeners)
        self._next_id = int(first_id)
        self._last_stamp_ns: int | None = None

    @property
    def tracks(self) -> int:
        return len(self._tracks)

    def diagnostics(self) -> dict[str, int]:
        """Return the counts, by name (for /diagnostics)."""
        return {f'tracks_{k}': v for k, v in asdict(self.counts).items()}

    def update(self, stamp_ns: int, result: DoorResult | None) -> list[TrackedDoor]:
        """
        Return the doors to publish for the capture at stamp_ns.

        `result` None: the detector did not run.
        """
        stamp_ns = int(stamp_ns)
        if self._last_stamp_ns is not None and stamp_ns < self._last_stamp_ns:
            # time went back (the next bag, a replay restarted): a new walk
            self._tracks = []
            self.counts.resets += 1
        self._last_stamp_ns = stamp_ns
        verified = list(result.doors) if result is not None else []
        if not self.options.enabled:
            return [self._untracked(stamp_ns, door) for door in verified]
        self._drop_stale(stamp_ns)
        predicted = {t.track_id: pose_filter.predict(t.state, stamp_ns, self.options.smoothing)
                     for t in self._tracks}
        pairs = self._associate(predicted, verified, self.options.gate.distance_m)
        measured: dict[int, str] = {}
        for track, door in pairs:
            self._measure(track, predicted[track.track_id], door, stamp_ns, verified=True)
            measured[track.track_id] = VERIFIED
        matched = {id(door) for _track, door in pairs}
        left = [door for door in verified if id(door) not in matched]
        waiting = [t for t in self._tracks if t.track_id not in measured]
        for track, door in self._associate(predicted, left, self.options.gate.reacquire_distance_m,
                                           tracks=waiting,
                                           reacquire=True):
            # its filter starts again at the door
            self._measure(track, None, door, stamp_ns, verified=True)
            measured[track.track_id] = VERIFIED
            matched.add(id(door))
        for door in verified:
            if id(door) not in matched:
                self._tracks.append(self._new_track(stamp_ns, door))
                measured[self._tracks[-1].track_id] = VERIFIED
        if self.options.hypotheses_continue and result is not None:
            measured.update(self._continue_with_hypotheses(stamp_ns, predicted, measured, result))
        return self._publish(stamp_ns, predicted, measured)

    # -- association ------------------------------------------------------------------------------

    def _gate(self, predicted: PoseState, distance_m: float) -> tuple[float, float]:
        """(metres, radians) a door may be from the track's prediction."""
        g = self.options.gate
        sx, sy, syaw = predicted.sigmas()
        return (min(distance_m + g.sigmas * math.hypot(sx, sy), g.max_distance_m),
                min(math.radians(g.yaw_deg) + g.sigmas * syaw, math.radians(g.max_yaw_deg)))

    def _associate(self, predicted: dict[int, PoseState], doors: list[Door], distance_m: float, *,
                   tracks: list[_Track] | None = None,
                   reacquire: bool = False) -> list[tuple[_Track, Door]]:
        """
        Pair tracks and doors greedily, nearest first, inside the gates.

        Nearest by centre distance plus YAW_COST_M_PER_RAD of yaw difference, so that an uncertain
        track's wide gate does not win. reacquire: a fixed gate of distance_m around the prediction
        or the last pose, the nearer.
        """
        options = self.options.gate
        costs = []
        for track in self._tracks if tracks is None else tracks:
            guesses = (predicted[track.track_id],
                       track.state) if reacquire else (predicted[track.track_id],)
            gate_m, gate_rad = ((distance_m, math.radians(options.max_yaw_deg)) if reacquire
                                else self._gate(guesses[0], distance_m))
            width_m = track.width_sum_m / track.verifications
            for k, door in enumerate(doors):
                x, y, _z = door.centre_xyz
                distance, dyaw = min((math.hypot(dx, dy), abs(dyaw)) for dx, dy, dyaw in
                                     (pose_filter.innovation(g, x, y, door.yaw_rad)
                                      for g in guesses))
                if distance <= gate_m and dyaw <= gate_rad and abs(door.width_m
                                                                   - width_m) <= options.width_m:
                    costs.append((distance + YAW_COST_M_PER_RAD * dyaw, track.track_id, k))
        pairs, used_tracks, used_doors = [], set(), set()
        by_id = {t.track_id: t for t in self._tracks}
        for _cost, track_id, k in sorted(costs):
            if track_id not in used_tracks and k not in used_doors:
                used_tracks.add(track_id)
                used_doors.add(k)
                pairs.append((by_id[track_id], doors[k]))
        return pairs

    def _continue_with_hypotheses(self, stamp_ns: int, predicted: dict[int, PoseState],
                                  measured: dict[int, str],
                                  result: DoorResult) -> dict[int, str]:
        """Measure confirmed tracks not verified now by this capture's unverified hypotheses."""
        waiting = [t for t in self._tracks if t.confirmed_ns is not None
                   and t.track_id not in measured]
        if not waiting:
            return {}
        # Hypotheses standing where a verified door of this capture is are that door, not another.
        # An unverified One-line hypothesis measured only its jamb: where the door is beside it
        # (the side, the width) is what verification decides, so by default it continues nothing.
        hypotheses = [c for c in result.candidates
                      if (c.hypothesis == TWO_LINE or self.options.one_line_continue)
                      and all(math.dist(c.centre_xyz,
                                        d.centre_xyz) > self.options.gate.hypothesis_distance_m
                              for d in result.doors)]
        out = {}
        for track, door in self._associate(predicted, hypotheses,
                                           self.options.gate.hypothesis_distance_m,
                                           tracks=waiting):
            if door.hypothesis != TWO_LINE and not self._guess_continues(
                track, predicted[track.track_id], door, hypotheses, stamp_ns
            ):
                continue
            self._measure(track, predicted[track.track_id], door, stamp_ns, verified=False)
            self.counts.hypothesis_measurements += 1
            out[track.track_id] = HYPOTHESIS
        return out

    def _guess_continues(self, track: _Track, predicted: PoseState, door: Door,
                         hypotheses: list[Door],
                         stamp_ns: int) -> bool:
        """
        Tell whether an unverified One-line hypothesis may measure the track.

        The hypothesis is a jamb, the side and width guessed. It may do so only shortly after the
        track's last measurement (door8's first capture, 1 s after a door of the bag before: a
        guess 1 m off the lagging prediction), and only when the guess on the jamb's other side is
        not about as near the prediction.
        """
        if stamp_ns - track.last_measured_ns > int(round(self.options.guess_max_age_s * NS_PER_S)):
            return False
        return not self._side_undecided(predicted, door, hypotheses)

    def _side_undecided(self, predicted: PoseState, door: Door, hypotheses: list[Door]) -> bool:
        """
        Tell whether a One-line hypothesis's twin lies in the track's gate too.

        The twin is the door on the other side of the same jamb, at most hypothesis_distance_m
        further from the prediction. Which side the door is on is then not measured (door3: the
        guess on the wrong side won on yaw over its twin 0.04 m nearer a lagging prediction, 0.72 m
        off the door).
        """
        gate_m, gate_rad = self._gate(predicted, self.options.gate.hypothesis_distance_m)
        for other in hypotheses:
            if (other is door or other.hypothesis == TWO_LINE
                    or abs(other.columns[0] - door.columns[0]) > JAMB_SAME_PX
                    or math.dist(other.centre_xyz[:2],
                                 door.centre_xyz[:2]) <= self.options.gate.hypothesis_distance_m):
                continue
            dx, dy, dyaw = pose_filter.innovation(predicted, other.centre_xyz[0],
                                                  other.centre_xyz[1], other.yaw_rad)
            near_m = math.hypot(*pose_filter.innovation(predicted, door.centre_xyz[0],
                                                        door.centre_xyz[1],
                                                        door.yaw_rad)[:2])
            # The twin decides nothing when clearly further (by a hypothesis's own error) than the
            # guess.
            if (math.hypot(dx, dy) <= min(gate_m, near_m + self.options.gate.hypothesis_distance_m)
                    and abs(dyaw) <= gate_rad):
                return True
        return False

    # -- track life -------------------------------------------------------------------------------

    def _new_track(self, stamp_ns: int, door: Door) -> _Track:
        x, y, _z = door.centre_xyz
        state = pose_filter.start(stamp_ns, x, y, door.yaw_rad, self.options.smoothing)
        track = _Track(self._next_id, state, door, stamp_ns, [stamp_ns], stamp_ns, 1, door.width_m,
                       door.height_m)
        self._next_id += 1
        self._confirm(track, stamp_ns)
        return track

    def _measure(self, track: _Track, predicted: PoseState | None, door: Door, stamp_ns: int, *,
                 verified: bool) -> None:
        """
        Measure the track by a door of this capture.

        `predicted` None: the filter starts at the door.
        """
        x, y, _z = door.centre_xyz
        options = self.options.smoothing
        state = pose_filter.start(stamp_ns, x, y, door.yaw_rad,
                                  options) if predicted is None else \
            pose_filter.update(predicted, x, y, door.yaw_rad, options)
        dx, dy, dyaw = pose_filter.innovation(state, x, y, door.yaw_rad)
        if math.hypot(dx, dy) > self.options.max_offset_m or abs(dyaw) > math.radians(
            self.options.max_offset_deg
        ):
            # Smoothing may not move a door away from where this capture saw it: the prediction was
            # wrong.
            state = pose_filter.start(stamp_ns, x, y, door.yaw_rad, options)
            self.counts.restarts += 1
        track.state = state
        track.last_measured_ns = stamp_ns
        track.hypothesis_door = None if verified else door
        if verified:
            track.hits_ns.append(stamp_ns)
            track.verifications += 1
            track.door = door
            track.width_sum_m += door.width_m
            track.height_sum_m += door.height_m
            self._confirm(track, stamp_ns)

    def _confirm(self, track: _Track, stamp_ns: int) -> None:
        window_ns = int(round(self.options.confirm_window_s * NS_PER_S))
        track.hits_ns = [s for s in track.hits_ns if s >= stamp_ns
                         - window_ns] or track.hits_ns[-1:]
        if track.confirmed_ns is None and len(track.hits_ns) >= self.options.confirm_captures:
            track.confirmed_ns = stamp_ns

    def _drop_stale(self, stamp_ns: int) -> None:
        drop_ns = int(round(self.options.drop_after_s * NS_PER_S))
        kept = [t for t in self._tracks if stamp_ns - t.last_verified_ns <= drop_ns]
        self.counts.dropped += len(self._tracks) - len(kept)
        self._tracks = kept

    # -- output -----------------------------------------------------------------------------------

    def _publish(self, stamp_ns: int, predicted: dict[int, PoseState],
                 measured: dict[int, str]) -> list[TrackedDoor]:
        coast_ns = int(round(self.options.coast_max_s * NS_PER_S))
        out = []
        for track in self._tracks:
            if track.confirmed_ns is None:
                continue
            evidence = measured.get(track.track_id)
            state = track.state
            if evidence is None:
                if stamp_ns - track.last_measured_ns > coast_ns:
                    continue
                evidence, state = PREDICTED, predicted[track.track_id]
                self.counts.predicted += 1
            door = self._door_at(track, state)
            if evidence == HYPOTHESIS and track.hypothesis_door is not None:
                # As measured: a hypothesis is no verified door to smooth; the filter's trend
                # carried indoor6's One-line yaw 2 deg further off than the hypothesis itself.
                h = track.hypothesis_door
                door = replace(door, centre_xyz=(h.centre_xyz[0], h.centre_xyz[1], 0.0),
                               yaw_rad=h.yaw_rad)
            out.append(TrackedDoor(track.track_id, door, evidence, track.first_seen_ns,
                                   track.confirmed_ns, track.confirmed_ns == stamp_ns))
        self.counts.tentative = sum(t.confirmed_ns is None for t in self._tracks)
        self.counts.confirmed = len(self._tracks) - self.counts.tentative
        self.counts.published += len(out)
        return out

    @staticmethod
    def _door_at(track: _Track, state: PoseState) -> Door:
        x, y = state.xy
        n = track.verifications
        return replace(track.door, centre_xyz=(x, y, 0.0), yaw_rad=state.yaw_rad,
                       width_m=track.width_sum_m / n, height_m=track.height_sum_m / n)

    def _untracked(self, stamp_ns: int, door: Door) -> TrackedDoor:
        self._next_id += 1
        return TrackedDoor(self._next_id - 1, door, VERIFIED, stamp_ns, stamp_ns, True)
