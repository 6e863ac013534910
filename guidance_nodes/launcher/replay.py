# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Replay bags through the supervised processing graph, optionally recording its outputs.

    stats = run_replay([ReplayJob(bag, record=out_bag)], ReplayOptions(lockstep=True))

Everything that can be checked is checked before a process starts: every bag opens and has the
input topics (BagError), every record folder is new (RecordError), every rig file loads (RigError),
every override names a node (OverrideError). Bags sharing one rig are replayed one after the other,
in time order, through one start of the graph (nodes start once, which is what makes the demo and
the regression suite fast); time never goes back for a running graph, so a bag that overlaps
another in time, or has another rig, gets a graph of its own. Not in lockstep, the nodes run with
use_sim_time and the player publishes /clock.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from dataclasses import field
import os
from pathlib import Path
import sys
import threading
import time

from guidance_nodes import paths
from guidance_nodes import topics
from guidance_nodes.launcher.bag_source import BagSource
from guidance_nodes.launcher.graph import child_specs
from guidance_nodes.launcher.graph import graph_commands
from guidance_nodes.launcher.graph import NodeSpec
from guidance_nodes.launcher.graph import PROCESSING_NODES
from guidance_nodes.launcher.player import Player
from guidance_nodes.launcher.player import ReplayError
from guidance_nodes.launcher.progress import ReplayStats
from guidance_nodes.launcher.progress import RESEND_AFTER_S
from guidance_nodes.launcher.record import BagRecorder
from guidance_nodes.launcher.record import check_new_bag_path
from guidance_nodes.launcher.record import DIAGNOSTICS_TYPES
from guidance_nodes.launcher.record import OUTPUT_TYPES
from guidance_nodes.launcher.record import RecordError
from guidance_nodes.launcher.supervisor import Supervisor
from guidance_nodes.rig import load_rig
from guidance_nodes.ros_support.transport import ensure_transport_profile

__all__ = ['ReplayJob', 'ReplayOptions', 'ReplayHooks', 'ReplayError', 'run_replay', 'resolve_rig']


# Lockstep: how long a pairing node waits for a capture's inputs. Nothing else is in flight, so the
# node waits for them (answering as soon as they are in) until shortly before the player would
# publish the capture again; live, 0.5-1 s keeps the graph at the camera's rate. Under load (a slow
# first frame of floor_plane, 2 shared cores) an input came 20-40 ms after floor_expansion's 0.5 s,
# and the capture was answered without floor ('no floor seen'): 2 of 3 regression runs lost one
# capture so.
LOCKSTEP_INPUT_WAIT_S = 0.75 * RESEND_AFTER_S
# on the critical path (door_detection is a side branch)
LOCKSTEP_WAITING_NODES = ('floor_expansion', 'free_space')


def lockstep_overrides(nodes: tuple[NodeSpec, ...]) -> tuple[str, ...]:
    """
    Return the input waits of lockstep replay for those of `nodes` that pair inputs.

    They come before the user's overrides.
    """
    names = {spec.name for spec in nodes}
    return tuple(f'{name}.input_wait_s:={LOCKSTEP_INPUT_WAIT_S}' for name in LOCKSTEP_WAITING_NODES
                 if name in names)


@dataclass(frozen=True)
class ReplayJob:
    bag: Path
    record: Path | None = None          # a new rosbag2 folder for the outputs


@dataclass(frozen=True)
class ReplayOptions:
    rate: float = 1.0
    lockstep: bool = False
    rig: Path | None = None                       # instead of each bag's rig.yaml
    overrides: tuple[str, ...] = ()               # 'node.name:=value'
    answer_timeout_s: float = 5.0                 # a capture without sectors by then is dropped
    ready_timeout_s: float = 120.0                # for the graph to come up
    max_captures: int | None = None               # per bag
    pair_tolerance_s: float = 0.04
    record_diagnostics: bool = True
    nodes: tuple[NodeSpec, ...] = PROCESSING_NODES
    env: dict[str, str] | None = None             # for the nodes (default: ours)
    echo_nodes: bool = False                      # node output on stderr (else only in log_dir)
    log_dir: Path | None = None
    progress: bool = True
    # subscribe to the outputs even when not recording
    tap_outputs: bool = False
    tap_topics: tuple[str, ...] = ()              # ... or only to these (a light benchmark)
    # a node that dies before it is seen in the graph, or within this (default
    # ready_timeout_s), cannot start
    startup_s: float | None = None
    say: Callable[[str], None] = field(default=lambda text: print(f'[guidance-launch] {text}',
                                                                  file=sys.stderr))


@dataclass
class ReplayHooks:
    """Observers of a replay (for benchmarks), called in the replay's thread."""

    # graph up, bag about to start
    before_bag: Callable[[Supervisor, BagSource], None] | None = None
    after_bag: Callable[[Supervisor, ReplayStats], None] | None = None
    # write(topic, data) for each output message of a job not recording
    sink: object | None = None


def resolve_rig(source: BagSource, rig: Path | None) -> Path:
    """
    Choose the rig: --rig, else the bag's rig.yaml, else the default rig.

    It is loaded once to fail early (RigError).
    """
    path = Path(rig) if rig else source.rig_file or paths.default_rig_file()
    load_rig(path)
    return path.resolve()


def size_mismatches(source: BagSource, rig_file: Path) -> list[str]:
    """
    Tell why the bag's images will not fit the rig (the nodes then refuse every frame).

    This is said before the replay starts.
    """
    rig = load_rig(rig_file)
    wanted = {topics.DEPTH_IMAGE: (rig.depth.width, rig.depth.height),
              source.fisheye_topic: (rig.fisheye.width, rig.fisheye.height)}
    return [
        f'{source.path}: its {topic} frames are {w}x{h}, the rig {rig_file} says'
        f' {wanted[topic][0]}x{wanted[topic][1]}: every one will be refused'
        for topic, (w, h) in source.image_sizes().items() if (w, h) != wanted[topic]]


def default_log_dir() -> Path:
    base = Path(os.environ.get('ROS_LOG_DIR') or Path.home() / '.ros' / 'log')
    return base / time.strftime('guidance-launch-%Y%m%d-%H%M%S') / str(os.getpid())


def run_replay(jobs: list[ReplayJob], options: ReplayOptions, *, stop: threading.Event
               | None = None,
               hooks: ReplayHooks | None = None) -> list[ReplayStats]:
    """Replay every job's bag (in order); raises GuidanceError subclasses with a clear message."""
    stop = stop or threading.Event()
    sources = [BagSource(job.bag) for job in jobs]
    _check_record_paths(jobs)
    rigs = [resolve_rig(source, options.rig) for source in sources]
    for source, rig in zip(sources, rigs):
        for warning in size_mismatches(source, rig):
            options.say(f'WARNING: {warning}')
    for source in sources:
        if source.damage:
            options.say(
                f'WARNING: {source.path} is damaged; replaying what can be read: {source.damage}'
            )
        if options.rig is None and source.rig_file is None:
            options.say(
                f'{source.path} has no rig.yaml: using the default rig {paths.default_rig_file()}'
            )
    # OverrideError early
    graph_commands(options.nodes, rig_file=rigs[0], overrides=options.overrides)
    log_dir = options.log_dir or default_log_dir()
    options.say(f'node logs: {log_dir}')

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions
    ensure_transport_profile()   # our participant moves images too: large shared-memory segments
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    results: list[ReplayStats | None] = [None] * len(jobs)
    spinner = None
    try:
        node = rclpy.create_node('guidance_replay', context=context)
        # one thread: rclpy's multi-threaded executor can leave a ready subscription untaken while
        # its callback group is busy, until some other message arrives (seen as /floor/plane
        # arriving late)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, name='replay-executor', daemon=True)
        spinner.start()
        input_types = {t: s.topics[t] for s in sources for t in s.input_topics}
        taps = player_taps(options, recording=any(job.record for job in jobs))
        player = Player(node, input_types=input_types, tap_types=taps)
        try:
            for rig, indices in plan_graphs(rigs, sources):
                _run_group(player, [jobs[i] for i in indices], [sources[i] for i in indices], rig,
                           options, log_dir, stop, results, indices, hooks or ReplayHooks())
                if stop.is_set():
                    break
        finally:
            executor.shutdown(timeout_sec=2.0)
            node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
        if spinner is not None:
            # no thread left in rclpy when the interpreter exits (it would abort)
            spinner.join(timeout=5.0)
    return [r for r in results if r is not None]


def _run_group(player: Player, jobs: list[ReplayJob], sources: list[BagSource], rig: Path,
               options: ReplayOptions, log_dir: Path, stop: threading.Event,
               results: list, indices: list[int], hooks: ReplayHooks) -> None:
    """Start the graph for one rig, replay its bags one after the other, stop the graph."""
    overrides = (lockstep_overrides(options.nodes) if options.lockstep
                 else ()) + tuple(options.overrides)
    commands = graph_commands(options.nodes, rig_file=rig, use_sim_time=not options.lockstep,
                              overrides=overrides)   # the user's last: they win
    supervisor = Supervisor(child_specs(options.nodes, commands), env=options.env,
                            startup_s=options.startup_s or options.ready_timeout_s,
                            echo=options.echo_nodes,
                            log_dir=log_dir, stop_timeout_s=4.5)
    supervisor.start()
    try:
        options.say(f'starting {len(commands)} nodes with rig {rig}')
        for n, (job, source, index) in enumerate(zip(jobs, sources, indices)):
            def wait_ready(settle_s: float, source=source) -> None:
                player.wait_ready(node_names=commands, input_topics=source.input_topics,
                                  fisheye_topic=source.fisheye_topic, check=supervisor.check,
                                  stop=stop,
                                  timeout_s=options.ready_timeout_s, need_sectors=True,
                                  mark_up=supervisor.mark_up, settle_s=settle_s,
                                  unavailable=lambda: supervisor.unavailable)
            wait_ready(1.0 if n == 0 else 0.2)
            restarts = [sum(supervisor.restarts.values())]

            def check() -> None:
                """
                Before each capture.

                Fail on a start failure; after a restart, wait for the node again.
                """
                supervisor.check()
                if options.lockstep and sum(supervisor.restarts.values()) != restarts[0]:
                    options.say('a node restarted: waiting for the graph before the next capture')
                    wait_ready(0.5)
                    restarts[0] = sum(supervisor.restarts.values())

            recorder = BagRecorder(job.record, player_taps(options, recording=True),
                                   rig_file=rig) if job.record else None
            player.sink = recorder if recorder is not None else hooks.sink
            if hooks.before_bag:
                hooks.before_bag(supervisor, source)
            try:
                stats = player.play(source, lockstep=options.lockstep, rate=options.rate,
                                    answer_timeout_s=options.answer_timeout_s, stop=stop,
                                    check=check, max_captures=options.max_captures,
                                    pair_tolerance_s=options.pair_tolerance_s,
                                    progress=options.progress)
                if not stop.is_set():
                    player.flush()
            finally:
                player.sink = None
                if recorder is not None:
                    stats_recorded = recorder.close()
            if recorder is not None:
                stats.recorded = stats_recorded
            stats.restarts = dict(supervisor.restarts)
            results[index] = stats
            if hooks.after_bag:
                hooks.after_bag(supervisor, stats)
            if stop.is_set():
                break
    finally:
        supervisor.stop()


def player_taps(options: ReplayOptions, *, recording: bool) -> dict[str, str] | None:
    """
    Return the topics the player subscribes to.

    Every output when recording or tapping, else tap_topics.
    """
    every = {**OUTPUT_TYPES, **(DIAGNOSTICS_TYPES if options.record_diagnostics else {})}
    if recording or options.tap_outputs:
        return every
    return {t: every[t] for t in options.tap_topics if t in every} or None


def _check_record_paths(jobs: list[ReplayJob]) -> None:
    seen: set[Path] = set()
    for job in jobs:
        if job.record is None:
            continue
        path = check_new_bag_path(job.record).resolve()
        if path in seen:
            raise RecordError(f'{job.record} is given twice as an output bag')
        seen.add(path)


def plan_graphs(rigs: list[Path], sources: list) -> list[tuple[Path, list[int]]]:
    """
    [(rig, job indices in replay order)], one entry per start of the graph.

    Jobs share a graph when their rig files have the same content and their bags follow each other
    in time (each starts after the previous one ended), so stamps only move forward for the nodes.
    """
    by_rig: dict[bytes, tuple[Path, list[int]]] = {}
    for i, rig in enumerate(rigs):
        by_rig.setdefault(rig.read_bytes(), (rig, []))[1].append(i)
    plan = []
    for rig, indices in by_rig.values():
        chains: list[list[int]] = []
        for i in sorted(indices, key=lambda j: (sources[j].start_ns, j)):
            chain = next((c for c in chains if sources[c[-1]].end_ns < sources[i].start_ns), None)
            if chain is None:
                chains.append([i])
            else:
                chain.append(i)
        plan += [(rig, chain) for chain in chains]
    return plan


if __name__ == '__main__':   # pragma: no cover - the command line is guidance_nodes.launcher.cli
    sys.exit('use: guidance-launch replay BAG')
